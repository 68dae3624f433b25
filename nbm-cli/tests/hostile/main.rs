//! Hostile input and faults: every case runs `nbm` in a child process under a wall-clock and a
//! memory limit, and must end in time with a clean exit status and a message, never a panic.
//!
//! - `load`: descriptors that are too big, too deep, too many or out of range;
//! - `runs`: valid models whose runs cannot progress (steps too small or too large, stalls,
//!   event storms) or whose summary could contradict itself;
//! - `faults`: signals, a full disk and concurrent runs, against the files they leave.

mod harness;
mod load;
mod runs;
mod faults;
