//! Modes followed over the frozen cam angles by the continuity of their shapes, so that a mode
//! keeps its identity where its frequency crosses another's.

use alloc::vec::Vec;

use nalgebra::{Complex, DVector};

use super::{Mode, Modes};

/// The modal assurance criterion of two mode shapes, `|aᴴb|² / ((aᴴa)(bᴴb))`: 1 for the same
/// shape (whatever its complex scale), 0 for orthogonal ones; 0 where either is zero, of another
/// length or not finite.
pub fn mac(a: &DVector<Complex<f64>>, b: &DVector<Complex<f64>>) -> f64 {
    if a.len() != b.len() {
        return 0.0;
    }
    let cross = a.dotc(b);
    let (aa, bb) = (a.dotc(a).re, b.dotc(b).re);
    let value = (cross.re * cross.re + cross.im * cross.im) / (aa * bb);
    if value.is_finite() {
        value.min(1.0)
    } else {
        0.0
    }
}

/// One mode followed over the states of [`track_modes`].
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    /// At each state, the mode's index among that state's oscillatory modes
    /// ([`Modes::oscillatory`]); `None` where none was left to assign.
    pub modes: Vec<Option<usize>>,
    /// At each state, the MAC of the mode's shape with its shape at the state before (1 at the
    /// first, NaN where either is missing).
    pub mac: Vec<f64>,
}

/// The lowest `count` oscillatory modes of the first of `states` (the modes at a sequence of
/// neighbouring states, such as the frozen cam angles of
/// [`modes_over_revolution`](super::modes_over_revolution) in order), each followed from one
/// state to the next by its shape: the pair of a tracked mode and a mode of the next state with
/// the best MAC is assigned first, then the best of the rest, and so on, among modes within a
/// factor of 1.5 in frequency. A ranking by frequency swaps modes where their frequencies cross;
/// this keeps each one. A mode with no candidate left at a state is `None` there, and is looked
/// for again at the next state from where it was last found.
pub fn track_modes<'a>(states: impl IntoIterator<Item = &'a Modes>, count: usize) -> Vec<Track> {
    let states: Vec<Vec<&Mode>> = states
        .into_iter()
        .map(|modes| modes.oscillatory().collect())
        .collect();
    let Some(first) = states.first() else {
        return Vec::new();
    };
    let mut tracks: Vec<Track> = (0..count.min(first.len()))
        .map(|k| Track {
            modes: alloc::vec![Some(k)],
            mac: alloc::vec![1.0],
        })
        .collect();
    // Each track's mode where it was last found: a mode missing at one state (left out of the
    // lowest ones, say) is looked for again at the next.
    let mut last: Vec<&Mode> = (0..tracks.len()).map(|k| first[k]).collect();
    for now in &states[1..] {
        let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
        for (t, before) in last.iter().enumerate() {
            for (k, mode) in now.iter().enumerate() {
                if near(before.frequency_hz, mode.frequency_hz) {
                    pairs.push((mac(&before.shape, &mode.shape), t, k));
                }
            }
        }
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut assigned: Vec<Option<(usize, f64)>> = alloc::vec![None; tracks.len()];
        let mut taken = alloc::vec![false; now.len()];
        for (value, t, k) in pairs {
            if assigned[t].is_none() && !taken[k] {
                assigned[t] = Some((k, value));
                taken[k] = true;
            }
        }
        for (t, (track, assignment)) in tracks.iter_mut().zip(assigned).enumerate() {
            let found = track.modes.last().is_some_and(Option::is_some);
            track.modes.push(assignment.map(|(k, _)| k));
            track.mac.push(match assignment {
                Some((_, value)) if found => value,
                _ => f64::NAN,
            });
            if let Some((k, _)) = assignment {
                last[t] = now[k];
            }
        }
    }
    tracks
}

/// Whether two frequencies (Hz) can be one mode's at neighbouring states: within a factor of
/// 1.5. The MAC alone can pair very different modes whose shapes one coordinate dominates (the
/// shapes mix radians and metres).
fn near(before: f64, now: f64) -> bool {
    now <= 1.5 * before && before <= 1.5 * now
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::ModeKind;

    fn mode(frequency: f64, shape: [f64; 3]) -> Mode {
        Mode {
            eigenvalue: Complex::new(-0.01, core::f64::consts::TAU * frequency),
            kind: ModeKind::Oscillatory,
            frequency_hz: frequency,
            damping_ratio: 0.0,
            shape: DVector::from_iterator(3, shape.iter().map(|&x| Complex::new(x, 0.0))),
        }
    }

    #[test]
    fn the_mac_of_a_shape_with_itself_is_one_whatever_its_scale() {
        let a = DVector::from_vec(alloc::vec![Complex::new(1.0, 0.0), Complex::new(0.5, 0.2)]);
        let b = a.map(|x| x * Complex::new(0.0, -3.0));
        assert!((mac(&a, &b) - 1.0).abs() < 1e-12);
        let c = DVector::from_vec(alloc::vec![Complex::new(-0.5, 0.2), Complex::new(1.0, 0.0)]);
        assert!(mac(&a, &c) < 0.5);
        let zero = DVector::zeros(2);
        assert_eq!(mac(&a, &zero), 0.0);
        assert_eq!(mac(&a, &DVector::zeros(3)), 0.0);
    }

    #[test]
    fn modes_whose_frequencies_cross_keep_their_shapes() {
        // Mode "x" rises from 10 to 30 Hz, mode "y" falls from 30 to 10: ranked by frequency they
        // swap at the crossing; tracked, each keeps its own shape.
        let (x, y, far) = ([1.0, 0.1, 0.0], [0.1, 1.0, 0.0], [0.0, 0.0, 1.0]);
        let data: Vec<Modes> = (0..9)
            .map(|k| {
                let fx = 10.0 + 2.5 * k as f64;
                let fy = 30.0 - 2.5 * k as f64;
                let mut modes = alloc::vec![mode(fx, x), mode(fy, y), mode(50.0, far)];
                modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
                Modes { modes }
            })
            .collect();
        let tracks = track_modes(&data, 2);
        assert_eq!(tracks.len(), 2);
        for (track, want) in tracks.iter().zip([x, y]) {
            for (k, (&index, &value)) in track.modes.iter().zip(&track.mac).enumerate() {
                let shape = &data[k].oscillatory().nth(index.unwrap()).unwrap().shape;
                assert_eq!(shape[0].re, want[0], "angle {k}");
                assert!(value > 0.999, "angle {k}: {value}");
            }
        }
        // Ranked, the lowest would be x, then y past the crossing.
        assert_eq!(tracks[0].modes.last(), Some(&Some(1)));
        assert!(track_modes(&[], 3).is_empty());
        assert!(track_modes(&data, 0).is_empty());
    }

    #[test]
    fn a_missing_mode_is_found_again_and_never_taken_for_a_distant_one() {
        // "far" looks like "x" but lies far above it: where "x" is missing, it is not taken.
        let (x, far) = ([1.0, 0.1, 0.0], [1.0, 0.0, 0.05]);
        let data: Vec<Modes> = (0..6)
            .map(|k| {
                let mut modes = alloc::vec![mode(50.0, far)];
                if k != 3 {
                    modes.insert(0, mode(10.0 + k as f64, x));
                }
                Modes { modes }
            })
            .collect();
        let tracks = track_modes(&data, 1);
        assert_eq!(
            tracks[0].modes,
            [Some(0), Some(0), Some(0), None, Some(0), Some(0)]
        );
        assert!(tracks[0].mac[3].is_nan() && tracks[0].mac[4].is_nan());
        assert!(tracks[0].mac[5] > 0.999);
    }
}
