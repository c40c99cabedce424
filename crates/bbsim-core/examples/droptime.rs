//! Diagnostic: wall time of the thesis drop in the library (no output files).
use bbsim_core::io::{overrides::apply_overrides, parse_model};
use bbsim_core::simulation::Simulation;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let text = apply_overrides(bbsim_core::THESIS_RIG_TOML, &args).unwrap();
    let model = parse_model(&text, "rig").unwrap();
    {
        use bbsim_core::integrate::{LinearlyImplicit, OdeSystem};
        let mut sim = Simulation::new(&model).unwrap();
        let sys = &mut sim.system;
        sys.set_failed(true);
        let n = sys.rotor.n;
        let mut y = sim.y0.clone();
        for i in 0..n {
            y[i] = 300e-6 * (0.8 * sys.rotor.translation[0][i] - 0.6 * sys.rotor.translation[1][i]);
        }
        let dim = sys.dim();
        let mut f = vec![0.0; dim];
        let t0 = std::time::Instant::now();
        for _ in 0..100_000 {
            sys.rhs(0.0, &y, &mut f);
            y[0] += 1e-30;
        }
        println!("rhs {:.2} µs", t0.elapsed().as_secs_f64() * 10.0);
        let k = sys.implicit_states().len();
        let mut jac = vec![0.0; k * k];
        let t0 = std::time::Instant::now();
        for _ in 0..100_000 {
            sys.jacobian(0.0, &y, &f, &mut jac);
            y[0] += 1e-30;
        }
        println!("jacobian {:.2} µs (k = {k})", t0.elapsed().as_secs_f64() * 10.0);
        let amb = &sys.ambs[0].model;
        let st = [1e-6, 1e-5, 0.5, 0.3];
        let mut d = [0.0; 4];
        let t0 = std::time::Instant::now();
        let mut acc = 0.0;
        for i in 0..1_000_000 {
            acc += amb.axis_derivatives(
                0,
                &st,
                bbsim_core::model::amb::AmbSwitches::ALL_OFF,
                1e-5 + i as f64 * 1e-15,
                0.0,
                2e-5,
                0.0,
                &mut d,
            );
        }
        println!("axis_derivatives {:.1} ns ({acc:e})", t0.elapsed().as_secs_f64() * 1000.0);
    }
    for _ in 0..3 {
        let t0 = std::time::Instant::now();
        let mut sim = Simulation::new(&model).unwrap();
        let setup = t0.elapsed().as_secs_f64();
        let mut count = 0u64;
        let s = sim.run(|_| count += 1, |_, _| {}).unwrap();
        let wall = t0.elapsed().as_secs_f64();
        println!(
            "setup {setup:.3} s, total {wall:.3} s, {} steps, {} rhs, {} samples, final {:.1} rpm",
            s.stats.accepted, s.stats.rhs_evaluations, count, s.final_speed_rpm
        );
    }
}

#[allow(dead_code)]
pub fn micro() {}
