//! What the benchmarks share: the state every model is timed at.

use nbm_runtime::coordinate::{Coordinate, Kind};
use nbm_testkit::oracle::State;
use rand::SeedableRng;

/// A random state seeded by the size (the same for every contender of a model, and every run),
/// with the shaft turned to 40°: mid-rise of branch 1's cam, so that the 1-BM does not time a
/// dwell (cheaper: no sine), while larger models have their cams spread over the revolution by
/// their phases, 3/8 to 1/2 of them in a rise or return.
pub fn state(coordinates: &[Coordinate]) -> State {
    let mut rng = rand::rngs::StdRng::seed_from_u64(coordinates.len() as u64);
    let mut state = nbm_testkit::random::state(&mut rng, coordinates);
    let turn = 40f64.to_radians() - state.q[0];
    for (i, coordinate) in coordinates.iter().enumerate() {
        if matches!(coordinate.kind, Kind::Motor | Kind::Station) {
            state.q[i] += turn;
        }
    }
    state
}
