//! The figure table: every number (or name) read off one design, each with its key, unit,
//! value and, where it has one, the crank angle at which it occurs. The analysis fills it from
//! the model's outputs and loops, the loads add theirs; constraints, objectives, the JSON, the
//! report and the command line all read it.

use crate::model::Unit;
use std::borrow::Cow;

/// A name that is most often a constant.
pub type Name = Cow<'static, str>;

/// A figure's value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A number in the figure's unit, SI.
    Number(f64),
    /// A name ("crank-rocker", "B1").
    Text(String),
    /// Declared but not available (an output without what it needs, a crank figure of a
    /// prescribed beat): null in the JSON, "n/a" in reports; with what the problem must give
    /// for it, where it can.
    Missing(Option<&'static str>),
}

/// What a figure belongs to besides the design as a whole.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Group {
    /// One loop of the linkage, named by the dyad point that closes it.
    Loop(String),
    /// A named breakdown, such as the mean lift by model term ("mean_lift_by_term").
    Breakdown(String),
}

/// Where a figure comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Origin {
    /// The design's dimensions alone.
    Design,
    /// The analysis of its motion.
    #[default]
    Motion,
    /// Its loads and power.
    Loads,
}

/// One figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// What it measures, shared by figures of the same quantity on different outputs
    /// ("flap_up"); constraints and objectives read the first figure of their quantity.
    pub quantity: Name,
    /// Its key, unique within its group, without the unit ("inner_flap_up").
    pub key: Name,
    /// What a reader calls it ("inner wing flap up, above horizontal").
    pub label: Name,
    /// The unit it is kept (SI) and shown in.
    pub unit: Unit,
    /// Its value.
    pub value: Value,
    /// The crank angle at which it occurs, radians in [0, 2 pi).
    pub at: Option<f64>,
    /// What it belongs to (`None`: the design).
    pub group: Option<Group>,
    /// Where it comes from.
    pub origin: Origin,
}

impl Figure {
    /// A number of the design as a whole.
    pub fn number(key: impl Into<Name>, label: impl Into<Name>, unit: Unit, value: f64) -> Figure {
        let key = key.into();
        Figure {
            quantity: key.clone(),
            key,
            label: label.into(),
            unit,
            value: Value::Number(value),
            at: None,
            group: None,
            origin: Origin::Motion,
        }
    }

    /// A name of the design as a whole.
    pub fn text(key: impl Into<Name>, label: impl Into<Name>, value: impl Into<String>) -> Figure {
        Figure {
            value: Value::Text(value.into()),
            ..Figure::number(key, label, Unit::Name, 0.0)
        }
    }

    /// The figure with the crank angle at which it occurs.
    pub fn at(mut self, crank_angle: f64) -> Figure {
        self.at = Some(crank_angle);
        self
    }

    /// A number of the design as a whole that may be missing (`None`: declared, not
    /// available).
    pub fn optional(
        key: impl Into<Name>,
        label: impl Into<Name>,
        unit: Unit,
        value: Option<f64>,
    ) -> Figure {
        let figure = Figure::number(key, label, unit, value.unwrap_or(0.0));
        match value {
            Some(_) => figure,
            None => figure.missing(None),
        }
    }

    /// The figure with its value missing (declared, not available), and what the problem
    /// must give for it, where it can.
    pub fn missing(mut self, hint: Option<&'static str>) -> Figure {
        self.value = Value::Missing(hint);
        self
    }

    /// The figure with its key prefixed (`prefix` + quantity), its quantity kept.
    pub fn prefixed(mut self, prefix: &str) -> Figure {
        if !prefix.is_empty() {
            self.key = format!("{prefix}{}", self.key).into();
        }
        self
    }

    /// The figure with its origin.
    pub fn from(mut self, origin: Origin) -> Figure {
        self.origin = origin;
        self
    }

    /// The figure as part of `group`.
    pub fn in_group(mut self, group: Group) -> Figure {
        self.group = Some(group);
        self
    }

    /// Its number, SI (`None` for a name or a missing value).
    pub fn si(&self) -> Option<f64> {
        match self.value {
            Value::Number(v) => Some(v),
            _ => None,
        }
    }

    /// Its number in the unit it is shown in.
    pub fn shown(&self) -> Option<f64> {
        self.si().map(|v| self.unit.shown(v))
    }
}

/// "label: value unit", with the crank angle where it occurs: `flap range: 55.140 deg`.
impl std::fmt::Display for Figure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: ", self.label)?;
        match (&self.value, self.shown()) {
            (Value::Text(text), _) => f.write_str(text)?,
            (_, Some(v)) if v.is_finite() => {
                write!(f, "{v:.*}", self.unit.decimals())?;
                if !self.unit.symbol().is_empty() {
                    write!(f, " {}", self.unit.symbol())?;
                }
            }
            _ => f.write_str("n/a")?,
        }
        match self.at {
            Some(at) if at.is_finite() => write!(f, " at crank angle {:.1} deg", at.to_degrees()),
            _ => Ok(()),
        }
    }
}

/// The figures of one design, in the order they were found.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Figures(Vec<Figure>);

impl Figures {
    /// Add a figure.
    pub fn push(&mut self, figure: Figure) {
        self.0.push(figure);
    }

    /// Add every figure of `other`.
    pub fn extend(&mut self, other: impl IntoIterator<Item = Figure>) {
        self.0.extend(other);
    }

    /// Every figure.
    pub fn iter(&self) -> std::slice::Iter<'_, Figure> {
        self.0.iter()
    }

    /// The first figure of `quantity` of the design as a whole.
    pub fn get(&self, quantity: &str) -> Option<&Figure> {
        self.0
            .iter()
            .find(|f| f.group.is_none() && f.quantity == quantity)
    }

    /// The figure of the design as a whole whose key is `key`.
    pub fn by_key(&self, key: &str) -> Option<&Figure> {
        self.0.iter().find(|f| f.group.is_none() && f.key == key)
    }

    /// The SI number of the first figure of `quantity` (`None` if missing or a name).
    pub fn si(&self, quantity: &str) -> Option<f64> {
        self.get(quantity).and_then(Figure::si)
    }

    /// The first figure of `quantity` in the unit it is shown in (deg, mm, ...).
    pub fn shown(&self, quantity: &str) -> Option<f64> {
        self.get(quantity).and_then(Figure::shown)
    }

    /// The name the first figure of `quantity` gives (`None` for a number or a missing value).
    pub fn text(&self, quantity: &str) -> Option<&str> {
        match &self.get(quantity)?.value {
            Value::Text(t) => Some(t),
            _ => None,
        }
    }

    /// The crank angle (rad) at which the first figure of `quantity` occurs.
    pub fn at(&self, quantity: &str) -> Option<f64> {
        self.get(quantity).and_then(|f| f.at)
    }

    /// The figures of one group, in order.
    pub fn of_group<'a>(&'a self, group: &'a Group) -> impl Iterator<Item = &'a Figure> + 'a {
        self.0
            .iter()
            .filter(move |f| f.group.as_ref() == Some(group))
    }

    /// The loops, in order: each loop's name (its dyad point).
    pub fn loops(&self) -> Vec<&str> {
        let mut names: Vec<&str> = Vec::new();
        for f in &self.0 {
            if let Some(Group::Loop(name)) = &f.group {
                if !names.contains(&name.as_str()) {
                    names.push(name);
                }
            }
        }
        names
    }

    /// The figure of `quantity` in loop `name`.
    pub fn of_loop(&self, name: &str, quantity: &str) -> Option<&Figure> {
        self.0.iter().find(|f| {
            f.quantity == quantity && matches!(&f.group, Some(Group::Loop(n)) if n == name)
        })
    }
}

impl<'a> IntoIterator for &'a Figures {
    type Item = &'a Figure;
    type IntoIter = std::slice::Iter<'a, Figure>;

    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}
