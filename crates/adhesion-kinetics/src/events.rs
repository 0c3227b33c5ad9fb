//! Bond events, per-step reports and an opt-in event log with lifetimes.

/// What happened to a ligand in a step.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum EventKind {
    /// A free ligand bound to a wall receptor.
    Formed,
    /// A bond ruptured, after living `lifetime` \[time\] and `updates` kinetics steps.
    Ruptured {
        /// Time from formation to rupture, `t_rupture − t_formed` \[time\].
        lifetime: f64,
        /// Number of [`crate::BondPopulation::update`] calls from formation to rupture (≥ 1); for a bond formed
        /// before step 1 and broken in step k it is k, so with constant P_r it is geometric with mean 1/P_r.
        updates: u64,
    },
}

/// One formation or rupture.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BondEvent {
    /// Id of the ligand.
    pub ligand_id: u64,
    /// Index of the wall in the [`crate::Substrate`].
    pub wall: usize,
    /// Step index passed to the `update` call in which it happened.
    pub step: u64,
    /// Population time at the end of that step \[time\] (the transition happened during the step).
    pub time: f64,
    /// Formation or rupture (with the bond's lifetime).
    pub kind: EventKind,
}

impl BondEvent {
    /// The bond lifetime \[time\] if this is a rupture.
    pub fn lifetime(&self) -> Option<f64> {
        match self.kind {
            EventKind::Ruptured { lifetime, .. } => Some(lifetime),
            EventKind::Formed => None,
        }
    }
}

/// Summary of one `update` call (the events themselves are in
/// [`crate::BondPopulation::last_events`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepReport {
    /// Bonds formed in the step.
    pub formed: usize,
    /// Bonds ruptured in the step.
    pub ruptured: usize,
    /// Closed bonds N_L after the step.
    pub n_bound: usize,
}

/// Append-only record of events over a run (opt-in: it grows, so keep it only when the history is wanted).
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EventLog {
    /// All recorded events, in the order recorded (within a step: the population's ligand order).
    pub events: Vec<BondEvent>,
}

impl EventLog {
    /// Empty log.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a step's events (e.g. `log.record(pop.last_events())`).
    pub fn record(&mut self, events: &[BondEvent]) {
        self.events.extend_from_slice(events);
    }

    /// Number of formations recorded.
    pub fn n_formed(&self) -> usize {
        self.events
            .iter()
            .filter(|e| matches!(e.kind, EventKind::Formed))
            .count()
    }

    /// Number of ruptures recorded.
    pub fn n_ruptured(&self) -> usize {
        self.events.len() - self.n_formed()
    }

    /// Lifetimes \[time\] of the ruptured bonds, in record order.
    pub fn lifetimes(&self) -> impl Iterator<Item = f64> + '_ {
        self.events.iter().filter_map(BondEvent::lifetime)
    }

    /// Mean lifetime of the ruptured bonds, `None` if none ruptured. Bonds still closed are not counted
    /// (right-censored), so this underestimates the mean when many bonds survive the run.
    pub fn mean_lifetime(&self) -> Option<f64> {
        let (n, s) = self
            .lifetimes()
            .fold((0usize, 0.0), |(n, s), l| (n + 1, s + l));
        (n > 0).then(|| s / n as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_counts_and_averages_lifetimes() {
        let f = BondEvent {
            ligand_id: 1,
            wall: 0,
            step: 3,
            time: 3.0,
            kind: EventKind::Formed,
        };
        let r = |l: f64| BondEvent {
            kind: EventKind::Ruptured {
                lifetime: l,
                updates: l as u64,
            },
            ..f
        };
        let mut log = EventLog::new();
        assert_eq!(log.mean_lifetime(), None);
        log.record(&[f, r(2.0), f, r(4.0)]);
        assert_eq!(log.n_formed(), 2);
        assert_eq!(log.n_ruptured(), 2);
        assert_eq!(log.mean_lifetime(), Some(3.0));
        assert_eq!(f.lifetime(), None);
    }
}
