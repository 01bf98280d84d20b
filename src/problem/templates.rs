//! Starter problem files, one per mechanism kind, as `flapsynth init KIND [NAME]` writes them:
//! every key of the kind's section with its unit and meaning in a comment, an `[analysis]`,
//! constraints that suit the kind, and for the four-bar a complete flap-range synthesis. Each
//! starter loads, analyses and (the four-bar) runs to a feasible design as written.

use super::name_problem;

/// The placeholder a template carries where the problem's name goes.
const NAME_PLACEHOLDER: &str = "NAME";

/// Every kind's starter, by the kind's name in files.
pub const STARTERS: &[(&str, &str)] = &[
    ("four_bar", include_str!("templates/four_bar.toml")),
    ("fold_wing", include_str!("templates/fold_wing.toml")),
    ("bat_wing", include_str!("templates/bat_wing.toml")),
    ("linkage", include_str!("templates/linkage.toml")),
    ("spring_wing", include_str!("templates/spring_wing.toml")),
    (
        "unfolding_wing",
        include_str!("templates/unfolding_wing.toml"),
    ),
];

/// Why a starter cannot be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum StarterError {
    /// No kind of that name.
    #[error("unknown kind {0:?}: use one of {list}", list = kind_list())]
    UnknownKind(String),
    /// A name a problem file would refuse.
    #[error("name {name:?}: {why}")]
    BadName {
        /// The name asked for.
        name: String,
        /// What is wrong with it.
        why: String,
    },
}

/// The kinds, as one comma-separated list.
fn kind_list() -> String {
    STARTERS
        .iter()
        .map(|(kind, _)| *kind)
        .collect::<Vec<_>>()
        .join(", ")
}

/// The starter problem of `kind`, named `name` (the default: `my_<kind>`).
pub fn starter(kind: &str, name: Option<&str>) -> Result<(String, String), StarterError> {
    let template = STARTERS
        .iter()
        .find(|(k, _)| *k == kind)
        .map(|(_, text)| *text)
        .ok_or_else(|| StarterError::UnknownKind(kind.to_string()))?;
    let name = name.map_or_else(|| format!("my_{kind}"), str::to_string);
    if let Some(why) = name_problem(&name) {
        return Err(StarterError::BadName { name, why });
    }
    // The name is free of quotes, backslashes and control characters (name_problem), so it stands in a TOML string
    // and in the comments as it is.
    Ok((name.clone(), template.replace(NAME_PLACEHOLDER, &name)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::Problem;

    #[test]
    fn every_starter_loads_as_its_own_kind_under_its_name() {
        for (kind, _) in STARTERS {
            let (name, text) = starter(kind, Some("first_design")).unwrap();
            assert_eq!(name, "first_design");
            let problem =
                Problem::parse(&text, "starter.toml").unwrap_or_else(|e| panic!("{kind}: {e}"));
            assert_eq!(problem.name, "first_design");
            assert_eq!(problem.mechanism.kind(), *kind);
            assert!(!text.contains(NAME_PLACEHOLDER), "{kind}");
        }
    }

    #[test]
    fn the_default_name_says_the_kind() {
        let (name, text) = starter("bat_wing", None).unwrap();
        assert_eq!(name, "my_bat_wing");
        assert!(text.contains("name = \"my_bat_wing\""));
    }

    #[test]
    fn an_unknown_kind_lists_the_kinds_and_a_bad_name_says_why() {
        let e = starter("six_bar", None).unwrap_err().to_string();
        assert!(
            e.contains("\"six_bar\"") && e.contains("four_bar, fold_wing"),
            "{e}"
        );
        let e = starter("four_bar", Some("a/b")).unwrap_err().to_string();
        assert!(e.starts_with("name \"a/b\": "), "{e}");
        assert!(starter("four_bar", Some("")).is_err());
    }
}
