//! Benchmark: the thesis event (1 s levitated, 6 s of drop, flexible rotor) through the
//! library, with the samples computed but not written. `--set`-style overrides as arguments:
//!
//! ```text
//! cargo run --release -p bbsim-core --example drop_benchmark -- solver.rtol=1e-5
//! ```
use bbsim_core::io::{overrides::apply_overrides, parse_model};
use bbsim_core::simulation::Simulation;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let text = match apply_overrides(bbsim_core::THESIS_RIG_TOML, &args) {
        Ok(t) => t,
        Err(e) => return eprintln!("error: {e}"),
    };
    let model = match parse_model(&text, "thesis_rig") {
        Ok(m) => m,
        Err(e) => return eprintln!("error: {e}"),
    };
    for run in 1..=3 {
        let t0 = std::time::Instant::now();
        let mut sim = match Simulation::new(&model) {
            Ok(s) => s,
            Err(e) => return eprintln!("error: {e}"),
        };
        let mut samples = 0u64;
        match sim.run(|_| samples += 1, |_, _| {}) {
            Ok(s) => println!(
                "run {run}: {:.3} s simulated in {:.3} s wall, {} steps ({} rejected), {} RHS evaluations, {} Jacobians, {samples} samples",
                s.simulated_s,
                t0.elapsed().as_secs_f64(),
                s.stats.accepted,
                s.stats.rejected,
                s.stats.rhs_evaluations,
                s.stats.jacobians
            ),
            Err(e) => return eprintln!("error: {e}"),
        }
    }
}
