//! What the compiler makes of a descriptor's structure: degrees of freedom, coordinate names and
//! layout, the symbolic model, and the build's dependency on the descriptor file.

use nbm_runtime::coordinate::{Coordinate, Kind};
use nbm_testkit::models::*;

#[test]
fn table1_degrees_of_freedom_and_coordinates() {
    assert_eq!(TableA::DOF, 5);
    assert_eq!(TableA::COORDINATES, ["phi0", "phi1", "phi2", "y1", "y2"]);
    assert_eq!(TableB::DOF, 7);
    assert_eq!(
        TableB::COORDINATES,
        ["phi0", "phi1", "phi2", "y1", "y2", "w1", "w2"]
    );
    assert_eq!(TableC::DOF, 7);
    assert_eq!(
        TableC::COORDINATES,
        ["phi0", "phi1", "phi2", "y1", "y2", "z1", "z2"]
    );
    assert_eq!(TableD::DOF, 9);
    assert_eq!(
        TableD::COORDINATES,
        ["phi0", "phi1", "phi2", "y1", "y2", "z1", "z2", "w1", "w2"]
    );
    assert_eq!(TableE::DOF, 7);
    assert_eq!(
        TableE::COORDINATES,
        ["phi0", "phi1", "phi2", "y1.1", "y1.2", "y2", "z2"]
    );
}

#[test]
fn camshaft16_has_65_coordinates_in_the_papers_order() {
    assert_eq!(Camshaft16::DOF, 65);
    let mut expected = vec!["phi0".to_string()];
    for prefix in ["phi", "y", "z", "w"] {
        expected.extend((1..=16).map(|j| format!("{prefix}{j}")));
    }
    assert_eq!(Camshaft16::COORDINATES.to_vec(), expected);
}

#[test]
fn irregular_models_name_chains_and_skip_missing_elements() {
    assert_eq!(CamOnMotor::COORDINATES, ["phi0", "phi2", "y1", "y2", "z2"]);
    assert_eq!(
        LongBranch::COORDINATES,
        ["phi0", "phi1", "phi2", "y1.1", "y1.2", "y1.3", "y2", "z1.1", "z1.2"]
    );
    assert_eq!(
        NoCam::COORDINATES,
        ["phi0", "phi1.1", "phi1.2", "phi2", "phi3", "y2", "y3", "z2"]
    );
    assert_eq!(ThreeSupports::DOF, 1 + 3 + 4 + 3 + 3);
}

/// Coordinate `kind` number `index` of `count` in `branch`.
fn coordinate(kind: Kind, branch: usize, index: usize, count: usize) -> Coordinate {
    Coordinate {
        kind,
        branch,
        index,
        count,
    }
}

#[test]
fn table1_e_coordinates_say_what_they_are() {
    use Kind::*;
    let expected = [
        coordinate(Motor, 0, 1, 1),
        coordinate(Station, 1, 1, 1),
        coordinate(Station, 2, 1, 1),
        coordinate(Main, 1, 1, 2),
        coordinate(Main, 1, 2, 2),
        coordinate(Main, 2, 1, 1),
        coordinate(Additional, 2, 1, 1),
    ];
    assert_eq!(TableE::COORDINATE_LAYOUT, expected);
    assert_eq!(
        expected.map(|c| c.to_string()),
        TableE::COORDINATES.map(String::from)
    );
}

#[test]
fn a_branch_of_several_stations_numbers_them() {
    use Kind::*;
    let expected = [
        coordinate(Motor, 0, 1, 1),
        coordinate(Station, 1, 1, 2),
        coordinate(Station, 1, 2, 2),
        coordinate(Station, 2, 1, 1),
        coordinate(Station, 3, 1, 1),
        coordinate(Main, 2, 1, 1),
        coordinate(Main, 3, 1, 1),
        coordinate(Additional, 2, 1, 1),
    ];
    assert_eq!(NoCam::COORDINATE_LAYOUT, expected);
    assert_eq!(
        expected.map(|c| c.to_string()),
        NoCam::COORDINATES.map(String::from)
    );
}

#[test]
fn bending_stations_are_one_per_branch() {
    let bendings: Vec<Coordinate> = TableB::COORDINATE_LAYOUT
        .into_iter()
        .filter(|c| c.kind == Kind::Bending)
        .collect();
    assert_eq!(
        bendings,
        [
            coordinate(Kind::Bending, 1, 1, 1),
            coordinate(Kind::Bending, 2, 1, 1)
        ]
    );
}

/// The symbolic form of Table 1 (a), checked by hand against docs/model.md, "Equations of
/// motion".
#[test]
fn table1_a_symbolic_model() {
    assert_eq!(
        TableA::EQUATIONS_TEXT,
        include_str!("snapshots/table1_a.txt")
    );
}

/// Table 1 (e): two main masses, an additional mass, in LaTeX.
#[test]
fn table1_e_symbolic_model_in_latex() {
    assert_eq!(
        TableE::EQUATIONS_LATEX,
        include_str!("snapshots/table1_e.tex")
    );
}

#[test]
fn camshaft16_symbolic_model_has_every_equation() {
    let text = Camshaft16::EQUATIONS_TEXT;
    let residual_rows = text.lines().filter(|l| l.starts_with("r[")).count();
    assert_eq!(residual_rows, 65);
    // The bending rows couple every station through K: 16 × 16 entries in Mc.
    let bending_stiffness = text
        .lines()
        .filter(|l| l.starts_with("Mc[w") && l.contains("K["))
        .count();
    assert_eq!(bending_stiffness, 16 * 16);
    // Every cam contact force acts on its station through Π′.
    for j in 1..=16 {
        assert!(
            text.contains(&format!("r[phi{j}] = J{j}*phi{j}''")),
            "station {j}"
        );
        assert!(
            text.contains(&format!("F{j}*P'{j}")),
            "contact force of branch {j}"
        );
    }
}

/// Cargo rebuilds a crate when a file in its dep-info changes: the descriptor must be there.
#[test]
fn the_descriptor_file_is_a_build_dependency() {
    let executable = std::env::current_exe().expect("test executable");
    let deps = executable.parent().expect("deps directory");
    let listed = std::fs::read_dir(deps)
        .expect("deps directory")
        .filter_map(Result::ok)
        .filter(|entry| {
            let name = entry.file_name().to_string_lossy().into_owned();
            name.starts_with("nbm_testkit-")
        })
        .filter(|entry| entry.path().extension().is_some_and(|e| e == "d"))
        .filter_map(|entry| std::fs::read_to_string(entry.path()).ok())
        .any(|depinfo| depinfo.contains("examples/models/camshaft16.yaml"));
    assert!(
        listed,
        "no dep-info of the nbm-testkit library (which compiles the 16-BM) in {} lists the \
         descriptor",
        deps.display()
    );
}
