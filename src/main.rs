fn main() {
    let p =
        flapsynth::problem::Problem::load(std::path::Path::new(&std::env::args().nth(1).unwrap()))
            .unwrap_or_else(|e| {
                eprintln!("{e}");
                std::process::exit(2)
            });
    let s = flapsynth::optimize::Study::run(&p).unwrap();
    let r = s.search.unwrap();
    println!(
        "{:?} obj {} feas {} evals {} t {:?}",
        r.variables.iter().map(|v| v.value).collect::<Vec<_>>(),
        r.objective,
        r.feasible,
        r.evaluations,
        r.wall_time
    );
    for m in &r.best.margins {
        println!("{} {:.3e}", m.name, m.margin);
    }
}
