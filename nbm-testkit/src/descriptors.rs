//! Whole descriptors as YAML text: random valid ones (every DE shape the rules allow, random MVE,
//! random parameters and cam laws) and the typical n-BM of the benchmarks. Text, because that is
//! what both a generated model (`from_yaml`, or `nbm_model!` on a file) and `DynamicModel` read.
//!
//! It needs nothing but `rand` (the feature `descriptors`), so that build scripts can use it.

use std::fmt::Write;

use rand::Rng;

/// The structure of a descriptor: DE (3 or 4 rows) and an optional MVE.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Structure {
    pub de: Vec<Vec<u32>>,
    pub mve: Option<Vec<Vec<u32>>>,
}

impl Structure {
    /// `n` typical branches: one shaft station, one main mass, one additional mass, and bending
    /// under every cam when `bending`.
    pub fn typical(n: usize, bending: bool) -> Structure {
        let rows = if bending { 4 } else { 3 };
        let de = (0..rows)
            .map(|k| {
                let mut row = vec![u32::from(k == 0)];
                row.extend(std::iter::repeat_n(1, n));
                row
            })
            .collect();
        Structure { de, mve: None }
    }

    /// A random valid structure: a number of branches drawn from `branches`, 0 to 3 elements of S1, S2 and S3
    /// per branch (never an empty branch, S3 only under a main mass), bending on or off, and an
    /// MVE whenever a branch hangs its additional chain on a main mass other than the last.
    pub fn random<R: Rng>(rng: &mut R, branches: std::ops::RangeInclusive<usize>) -> Structure {
        let n = rng.gen_range(branches);
        let bending = rng.gen_bool(0.5);
        let mut de = vec![vec![1], vec![0], vec![0]];
        if bending {
            de.push(vec![0]);
        }
        let mut anchors = vec![0];
        for _ in 0..n {
            let (stations, mains, additionals) = loop {
                let mains = rng.gen_range(0..=3);
                let stations = rng.gen_range(0..=3);
                let additionals = if mains > 0 { rng.gen_range(0..=3) } else { 0 };
                if stations + mains > 0 {
                    break (stations, mains, additionals);
                }
            };
            de[0].push(stations);
            de[1].push(mains);
            de[2].push(additionals);
            if bending {
                de[3].push(u32::from(mains > 0 && rng.gen_bool(0.7)));
            }
            anchors.push(if additionals > 0 && mains > 1 && rng.gen_bool(0.5) {
                rng.gen_range(1..mains)
            } else {
                0
            });
        }
        if bending && de[3].iter().all(|&w| w == 0) {
            // A fourth row with no bending station: put one under the first cam, or drop it.
            match (1..=n).find(|&j| de[1][j] > 0) {
                Some(j) => de[3][j] = 1,
                None => {
                    de.pop();
                }
            }
        }
        let bending = de.len() == 4;
        let mve = anchors.iter().any(|&a| a > 0).then(|| {
            let zeros = vec![0; n + 1];
            let mut mve = vec![zeros.clone(), zeros.clone(), anchors];
            if bending {
                mve.push(zeros);
            }
            mve
        });
        Structure { de, mve }
    }

    pub fn branches(&self) -> usize {
        self.de[0].len() - 1
    }

    fn bending_stations(&self) -> usize {
        self.de
            .get(3)
            .map_or(0, |row| row.iter().sum::<u32>() as usize)
    }

    /// The `de:` (and `mve:`) lines of the descriptor.
    pub fn yaml(&self) -> String {
        let matrix = |rows: &[Vec<u32>]| {
            rows.iter()
                .map(|r| format!("  - {r:?}\n"))
                .collect::<String>()
        };
        let mut out = format!("de:\n{}", matrix(&self.de));
        if let Some(mve) = &self.mve {
            out.push_str(&format!("mve:\n{}", matrix(mve)));
        }
        out
    }
}

/// What a set of parameters is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Regime {
    /// Damped, driven by a linear motor characteristic, cams of every kind.
    Forced,
    /// Undamped, undriven, with smooth (Fourier) cams: energy is conserved.
    Conservative,
}

/// Support layouts of the bending shaft, as (fraction of the length, kind): simply supported,
/// cantilever, three bearings, propped cantilever.
pub const SUPPORT_LAYOUTS: [&[(f64, &str)]; 4] = [
    &[(0.0, "pinned"), (1.0, "pinned")],
    &[(0.0, "clamped")],
    &[(0.0, "pinned"), (0.5, "pinned"), (1.0, "pinned")],
    &[(0.0, "clamped"), (1.0, "pinned")],
];

/// The `params:` mapping for a structure, with random values of realistic magnitude and a
/// random support layout.
pub fn random_params<R: Rng>(rng: &mut R, structure: &Structure, regime: Regime) -> String {
    let layout = rng.gen_range(0..SUPPORT_LAYOUTS.len());
    random_params_on(rng, structure, regime, SUPPORT_LAYOUTS[layout])
}

/// As [`random_params`], on the given support layout.
pub fn random_params_on<R: Rng>(
    rng: &mut R,
    structure: &Structure,
    regime: Regime,
    supports: &[(f64, &str)],
) -> String {
    let damped = regime == Regime::Forced;
    let mut out = String::from("params:\n");
    let damping = |rng: &mut R| -> String {
        match (damped, rng.gen_bool(0.5)) {
            (false, _) => "b: 0.0".to_string(),
            (true, true) => format!("zeta: {}", rng.gen_range(0.01..0.1)),
            (true, false) => format!("b: {}", rng.gen_range(1.0..50.0)),
        }
    };
    let drive = if damped {
        format!(
            "{{ linear: {{ torque: {}, speed: {}, slope: {} }} }}",
            rng.gen_range(10.0..50.0),
            rng.gen_range(30.0..80.0),
            rng.gen_range(1.0..20.0)
        )
    } else {
        "{ constant: 0.0 }".to_string()
    };
    let _ = writeln!(
        out,
        "  motor: {{ inertia: {}, drive: {drive} }}",
        rng.gen_range(0.2..1.0)
    );
    // Defaults every branch inherits; each branch then overrides its chains element by element.
    let _ = writeln!(out, "  branch:");
    let _ = writeln!(
        out,
        "    shaft: {{ inertia: 2.0e-3, stiffness: 5.0e4, {} }}",
        damping(rng)
    );
    let _ = writeln!(out, "  branches:");
    for j in 1..=structure.branches() {
        let (stations, mains, additionals) = (
            structure.de[0][j] as usize,
            structure.de[1][j] as usize,
            structure.de[2][j] as usize,
        );
        let _ = writeln!(out, "    {j}:");
        if stations > 0 {
            let entries: Vec<String> = (0..stations)
                .map(|_| {
                    format!(
                        "{{ inertia: {}, stiffness: {}, {} }}",
                        rng.gen_range(1e-3..5e-3),
                        rng.gen_range(2e4..1e5),
                        damping(rng)
                    )
                })
                .collect();
            // A list shorter than the chain repeats its last entry: sometimes rely on it.
            let written = rng.gen_range(1..=stations);
            let _ = writeln!(out, "      shaft: [{}]", entries[..written].join(", "));
        }
        if mains > 0 {
            let entries: Vec<String> = (0..mains)
                .map(|_| {
                    format!(
                        "{{ mass: {}, stiffness: {}, {}, closing: {{ stiffness: {}, {}, force: {} }} }}",
                        rng.gen_range(0.1..0.5),
                        rng.gen_range(1e6..8e6),
                        damping(rng),
                        rng.gen_range(1e4..4e4),
                        damping(rng),
                        rng.gen_range(100.0..400.0)
                    )
                })
                .collect();
            let _ = writeln!(out, "      main: [{}]", entries.join(", "));
            let _ = writeln!(out, "      cam: {}", cam(rng, regime));
        }
        if additionals > 0 {
            let entries: Vec<String> = (0..additionals)
                .map(|_| {
                    format!(
                        "{{ mass: {}, stiffness: {}, {} }}",
                        rng.gen_range(0.05..0.2),
                        rng.gen_range(5e6..2e7),
                        damping(rng)
                    )
                })
                .collect();
            let _ = writeln!(out, "      additional: [{}]", entries.join(", "));
        }
    }
    let bendings = structure.bending_stations();
    if structure.de.len() == 4 {
        out.push_str(&bending(rng, bendings, damped, supports));
    }
    out
}

fn cam<R: Rng>(rng: &mut R, regime: Regime) -> String {
    let lift = rng.gen_range(0.005..0.012);
    let phase = rng.gen_range(0.0..360.0);
    if regime == Regime::Conservative {
        return format!(
            "{{ fourier: {{ a0: {}, a: [{}, {}], b: [{}, {}] }}, phase_deg: {phase} }}",
            lift / 2.0,
            -lift / 2.0,
            rng.gen_range(-0.1..0.1) * lift,
            rng.gen_range(-0.1..0.1) * lift,
            rng.gen_range(-0.05..0.05) * lift
        );
    }
    let laws = [
        "cycloidal",
        "harmonic",
        "poly345",
        "poly4567",
        "modified_sine",
        "modified_trapezoid",
    ];
    match rng.gen_range(0..5) {
        0 | 1 => {
            let rise = rng.gen_range(60.0..120.0);
            let top = rng.gen_range(0.0..60.0);
            let back = rng.gen_range(60.0..120.0);
            let mut law = || laws[rng.gen_range(0..laws.len())];
            format!(
                "{{ profile: [{{ rise: {{ law: {}, angle_deg: {rise}, lift: {lift} }} }}, \
                 {{ dwell: {{ angle_deg: {top} }} }}, {{ return: {{ law: {}, angle_deg: {back} }} }}, \
                 {{ dwell: {{ angle_deg: {} }} }}], phase_deg: {phase} }}",
                law(),
                law(),
                360.0 - rise - top - back
            )
        }
        2 => {
            let samples: Vec<String> = (0..72)
                .map(|k| {
                    let x = std::f64::consts::TAU * k as f64 / 72.0;
                    format!(
                        "{}",
                        lift * (0.5 - 0.5 * x.cos()) * (1.0 + 0.2 * (2.0 * x).sin())
                    )
                })
                .collect();
            format!("{{ table: [{}], phase_deg: {phase} }}", samples.join(", "))
        }
        3 => format!(
            "{{ fourier: {{ a0: {}, a: [{}, {}], b: [{}] }}, phase_deg: {phase} }}",
            lift / 2.0,
            -lift / 2.0,
            0.1 * lift,
            0.05 * lift
        ),
        // A gear-like linear law: the lift grows with the angle by about a lift per revolution.
        _ => format!(
            "{{ linear: {{ ratio: {} }}, phase_deg: {phase} }}",
            lift / std::f64::consts::TAU
        ),
    }
}

/// The `bending:` mapping: stations spread along a 1.2 m shaft on the given supports.
fn bending<R: Rng>(rng: &mut R, stations: usize, damped: bool, layout: &[(f64, &str)]) -> String {
    let length = 1.2;
    let at: Vec<String> = (0..stations)
        .map(|b| {
            let mut x: f64 = (b as f64 + 0.5) / stations.max(1) as f64 + rng.gen_range(-0.01..0.01);
            // Keep stations off the supports, where the shaft does not bend at all.
            if let Some((s, _)) = layout.iter().find(|(s, _)| (x - s).abs() < 0.03) {
                x = if x < *s { s - 0.04 } else { s + 0.04 };
            }
            format!("{}", x * length)
        })
        .collect();
    let supports: Vec<String> = layout
        .iter()
        .map(|(s, kind)| format!("{{ at: {}, kind: {kind} }}", s * length))
        .collect();
    let zeta = if damped {
        rng.gen_range(0.01..0.05)
    } else {
        0.0
    };
    format!(
        "  bending:\n    zeta: {zeta}\n    stations: {{ at: [{}], mass: {} }}\n    beam: {{ length: {length}, EI: {}, supports: [{}] }}\n",
        at.join(", "),
        rng.gen_range(0.5..1.5),
        rng.gen_range(5e3..1e4),
        supports.join(", ")
    )
}

/// A random valid descriptor: structure and parameters.
pub fn random_descriptor<R: Rng>(
    rng: &mut R,
    branches: std::ops::RangeInclusive<usize>,
    regime: Regime,
) -> String {
    let structure = Structure::random(rng, branches);
    let params = random_params(rng, &structure, regime);
    format!("{}{params}", structure.yaml())
}
