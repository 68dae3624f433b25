//! The README's quick start: each step's descriptor loads with the coordinates the README names,
//! the last one compiles as the README shows, and every YAML excerpt the README gives is in its
//! step's file, so that the text cannot drift from what runs.

use nbm_runtime::nalgebra::{DVector, SVector};
use nbm_runtime::{nbm_model, DynamicModel, Model, System};
use rand::SeedableRng;

nbm_model! { pub struct Head = "examples/models/quickstart/4_bending.yaml"; }

const README: &str = include_str!("../README.md");

/// Each step's file and the coordinates its opening comment promises.
const STEPS: [(&str, &str, &[&str]); 4] = [
    (
        "1_one_branch.yaml",
        include_str!("../examples/models/quickstart/1_one_branch.yaml"),
        &["phi0", "phi1", "y1"],
    ),
    (
        "2_valve.yaml",
        include_str!("../examples/models/quickstart/2_valve.yaml"),
        &["phi0", "phi1", "y1", "z1"],
    ),
    (
        "3_two_branches.yaml",
        include_str!("../examples/models/quickstart/3_two_branches.yaml"),
        &["phi0", "phi1", "phi2", "y1", "y2.1", "y2.2", "z1", "z2"],
    ),
    (
        "4_bending.yaml",
        include_str!("../examples/models/quickstart/4_bending.yaml"),
        &[
            "phi0", "phi1", "phi2", "y1", "y2.1", "y2.2", "z1", "z2", "w1", "w2",
        ],
    ),
];

#[test]
fn every_step_loads_with_the_coordinates_the_readme_names() {
    for (name, text, coordinates) in STEPS {
        let model = DynamicModel::from_yaml(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(model.coordinates(), coordinates, "{name}");
        let promised = format!("N = {}", coordinates.len());
        assert!(text.contains(&promised), "{name} does not say {promised}");
    }
}

#[test]
fn the_last_step_compiles_into_the_model_it_loads_into() {
    let compiled = Head::new(HeadParams::default()).expect("the descriptor's parameters");
    assert_eq!(Head::DOF, 10);
    let interpreted = DynamicModel::from_yaml(STEPS[3].1).expect("loads");
    let mut rng = rand::rngs::StdRng::seed_from_u64(4);
    for _ in 0..10 {
        let s = nbm_testkit::random::state(&mut rng, &compiled.layout());
        let (q, qd, _) = s.fixed::<10>();
        let mut fast = SVector::<f64, 10>::zeros();
        Model::acceleration(&compiled, s.t, &q, &qd, &mut fast);
        let mut slow = DVector::zeros(10);
        System::acceleration(&interpreted, s.t, &s.q, &s.qd, &mut slow);
        for i in 0..10 {
            let scale = slow[i].abs().max(1.0);
            assert!(
                (fast[i] - slow[i]).abs() <= 1e-12 * scale,
                "q̈[{i}]: {} vs {}",
                fast[i],
                slow[i]
            );
        }
    }
}

#[test]
fn every_yaml_excerpt_of_the_quick_start_is_in_its_step() {
    let start = README
        .find("## Quick start")
        .expect("the README has a quick start");
    let end = start
        + README[start + 1..]
            .find("\n## ")
            .expect("a section follows")
        + 1;
    let quick_start = &README[start..end];
    let mut excerpts = 0;
    for (at, _) in quick_start.match_indices("```yaml\n") {
        let yaml = &quick_start[at + 8..];
        let yaml = &yaml[..yaml.find("```").expect("a closed block")];
        // The step is the number of the last "**N. …**" heading before the block.
        let heading = quick_start[..at].rfind("\n**").expect("a step heading") + 3;
        let step = quick_start[heading..]
            .chars()
            .next()
            .and_then(|c| c.to_digit(10));
        let (name, text, _) = STEPS[step.expect("a numbered step") as usize - 1];
        assert!(
            text.contains(yaml),
            "this excerpt is not in {name}:\n{yaml}"
        );
        excerpts += 1;
    }
    assert_eq!(excerpts, 7, "the quick start's YAML excerpts");
}
