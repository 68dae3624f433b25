//! load cases (being written)

#[allow(unused_imports)]
use crate::harness::*;
