//! The fraction done of a long computation (a drop's setup: the rotor's assembly and modal
//! reduction), reported to whoever shows it (the CLI's progress bar) without this library
//! knowing how it is shown.

/// Reports fractions 0 … 1 of a piece of work to a callback. A part of the work gets its own
/// [`Progress`] over a span of the whole ([`Progress::part`]), so that each step reports its own
/// 0 … 1 and the caller sees one fraction rising from 0 to 1.
pub struct Progress<'a> {
    report: &'a mut dyn FnMut(f64),
    start: f64,
    span: f64,
}

impl<'a> Progress<'a> {
    /// The whole work, reported to `report`.
    pub fn new(report: &'a mut dyn FnMut(f64)) -> Progress<'a> {
        Progress { report, start: 0.0, span: 1.0 }
    }

    /// Reports that `fraction` (0 … 1) of this part is done.
    pub fn set(&mut self, fraction: f64) {
        (self.report)(self.start + self.span * fraction.clamp(0.0, 1.0));
    }

    /// The part of this work from fraction `from` to `to` of it.
    pub fn part(&mut self, from: f64, to: f64) -> Progress<'_> {
        let (from, to) = (from.clamp(0.0, 1.0), to.clamp(0.0, 1.0));
        Progress {
            report: &mut *self.report,
            start: self.start + self.span * from,
            span: self.span * (to - from).max(0.0),
        }
    }
}

/// Runs `f` with a [`Progress`] that reports nowhere.
pub fn unreported<T>(f: impl FnOnce(&mut Progress<'_>) -> T) -> T {
    let mut sink = |_: f64| {};
    f(&mut Progress::new(&mut sink))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parts_map_onto_the_whole() {
        let mut seen = Vec::new();
        let mut record = |f: f64| seen.push(f);
        let mut p = Progress::new(&mut record);
        p.set(0.1);
        {
            let mut q = p.part(0.2, 0.6);
            q.set(0.5);
            q.part(0.5, 1.0).set(1.0);
        }
        p.set(2.0);
        let want = [0.1, 0.4, 0.6, 1.0];
        assert_eq!(seen.len(), want.len());
        assert!(seen.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12), "{seen:?}");
    }
}
