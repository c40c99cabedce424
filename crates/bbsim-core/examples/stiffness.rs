//! Diagnostic: the spectrum of the drop equations' Jacobian at chosen times of the thesis drop.
use bbsim_core::integrate::{Dopri5, OdeSystem, StepSettings};
use bbsim_core::io::{overrides::apply_overrides, parse_model};
use bbsim_core::simulation::Simulation;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let text = apply_overrides(bbsim_core::THESIS_RIG_TOML, &args).unwrap();
    let model = parse_model(&text, "rig").unwrap();
    let mut sim = Simulation::new(&model).unwrap();
    let n = sim.y0.len();
    println!(
        "modal frequencies (Hz): {:?}",
        sim.system.rotor.frequencies.iter().map(|w| (w / 6.283185307179586).round()).collect::<Vec<_>>()
    );
    if std::env::var("ONLY_FREQ").is_ok() {
        return;
    }
    let settings = StepSettings { rtol: 1e-6, atol: sim.atol.clone(), h_max: 1e-3, h_min: 1e-14, h_initial: 1e-6 };
    let mut ig = Dopri5::new(settings, 0.0, &sim.y0);
    let sys = &mut sim.system;
    let times = [1.2, 1.5, 2.0, 3.0];
    let mut k = 0;
    let mut hs = vec![];
    while ig.t < 3.0 {
        let lim = if !sys.failed() { 1.0 } else { times[k] };
        let t0 = ig.t;
        ig.step(sys, lim).unwrap();
        hs.push(ig.t - t0);
        if !sys.failed() && ig.t >= 1.0 {
            sys.set_failed(true);
            let y = ig.y.clone();
            ig.reset(ig.t, &y);
        }
        if sys.failed() && ig.t >= times[k] {
            let hmean = hs.iter().rev().take(1000).sum::<f64>() / 1000.0;
            println!("t = {:.3}  mean h of last 1000 steps {:.3e}", ig.t, hmean);
            let y = ig.y.clone();
            let mut f0 = vec![0.0; n];
            sys.rhs(ig.t, &y, &mut f0);
            for b in 0..sys.bearings.len() {
                let c = &sys.last_contacts[b];
                println!("  bb{b} Fn {:.1} vs {:.4} pen {:.2e}", c.normal_force, c.slip_velocity, c.penetration);
            }
            let mut jac = faer::Mat::<f64>::zeros(n, n);
            let mut f1 = vec![0.0; n];
            for j in 0..n {
                let mut yp = y.clone();
                let d = 1e-7 * (y[j].abs() + sim.atol[j] / 1e-6 * 1e-3);
                yp[j] += d;
                sys.rhs(ig.t, &yp, &mut f1);
                for i in 0..n {
                    jac[(i, j)] = (f1[i] - f0[i]) / d;
                }
            }
            let ev = jac.eigenvalues().unwrap();
            let mut ev: Vec<_> = ev.into_iter().collect();
            ev.sort_by(|a, b| b.norm().partial_cmp(&a.norm()).unwrap());
            for e in ev.iter().take(6) {
                println!("  λ = {:.3e} {:+.3e}i  |λ| {:.3e}", e.re, e.im, e.norm());
            }
            // diagonal entries with largest magnitude
            let mut d: Vec<(usize, f64)> = (0..n).map(|i| (i, jac[(i, i)])).collect();
            d.sort_by(|a, b| b.1.abs().partial_cmp(&a.1.abs()).unwrap());
            println!("  largest diagonal: {:?} (rotor n = {}, bb offset {})", &d[..4], sys.rotor.n, sys.bb_offset);
            k += 1;
            if k == times.len() {
                break;
            }
        }
    }
}
#[allow(dead_code)]
fn unused() {}
