//! lbm-core's thread team as the immersed boundary's part runner.

use ibm_mls::PartRunner;
use lbm_core::Team;
use std::sync::Arc;

/// The team that runs the fluid's rows also runs the immersed boundary's blocks of markers
/// ([`ibm_mls::Ibm::set_runner`]): one part per team member.
#[derive(Debug, Clone)]
pub struct TeamRunner(pub Arc<Team>);

impl PartRunner for TeamRunner {
    fn parts(&self) -> usize {
        self.0.size()
    }
    fn run(&self, job: &(dyn Fn(usize) + Sync)) {
        self.0.run(job);
    }
}
