//! SIGINT and SIGTERM ask a run to stop at the end of the step in progress, so that its
//! recorders finish (the samples so far, a summary with `status = "interrupted"`) and the
//! process exits with the shell's code for the signal, 128 + its number (130, 143).
//! A second signal while the run winds down ends the process at once.

use signal_hook::consts::{SIGINT, SIGTERM};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The stop request the signal handlers raise, and which signal raised it.
pub struct StopSignals {
    /// Set by the first SIGINT or SIGTERM; hand it to `Simulation::stop_on`.
    pub flag: Arc<AtomicBool>,
    signal: Arc<AtomicUsize>,
}

impl StopSignals {
    /// Installs the handlers for SIGINT and SIGTERM.
    pub fn install() -> std::io::Result<Self> {
        let flag = Arc::new(AtomicBool::new(false));
        let signal = Arc::new(AtomicUsize::new(0));
        for sig in [SIGINT, SIGTERM] {
            // Registered first, so it sees the flag as the previous signal left it.
            signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, flag.clone())?;
            signal_hook::flag::register_usize(sig, signal.clone(), sig as usize)?;
            signal_hook::flag::register(sig, flag.clone())?;
        }
        Ok(Self { flag, signal })
    }

    /// The exit code for the signal that stopped the run: 128 + its number.
    pub fn exit_code(&self) -> u8 {
        let sig = self.signal.load(Ordering::Relaxed);
        u8::try_from(128 + sig).unwrap_or(u8::MAX)
    }
}
