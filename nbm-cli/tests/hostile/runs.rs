//! Valid models whose runs cannot progress, and summaries that could contradict themselves:
//! each ends within the harness's wall limit with a clear status and message.

use crate::harness::*;

/// The example follower with one value of its descriptor replaced.
fn weak_spring_with(name: &str, from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(example("weak_spring")).expect("the example");
    assert!(text.contains(from), "{from} not in the example");
    descriptor(name, text.replace(from, to))
}

fn simulate(model: &str, name: &str, args: &[&str]) -> Run {
    // A folder of its own: `descriptor` may have written the model into `scratch(name)`.
    let out = scratch(&format!("{name}-run")).join("out");
    let out = out.to_str().expect("a UTF-8 path");
    let mut all = vec!["simulate", model];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", out]);
    nbm(&all)
}

#[test]
fn a_speed_of_1e_9_rpm_ends_at_the_step_floor() {
    let run = simulate(&example("weak_spring"), "slow", &["--rpm", "1e-9"]);
    run.failed("the run cannot progress: the step");
    assert!(
        run.stderr
            .contains("a revolution at the starting speed takes 6.000e10 s"),
        "{run:?}"
    );
    assert!(run.stderr.contains("held down by the error of"), "{run:?}");
}

#[test]
fn an_rk4_step_of_1e_12_is_refused_at_once() {
    let run = simulate(
        &example("weak_spring"),
        "fine",
        &["--rpm", "1000", "--method", "rk4", "--step", "1e-12"],
    );
    run.rejected("the fixed step 1e-12 s would take 6.000e10 steps a revolution");
}

#[test]
fn a_shaft_of_1e15_ends_on_its_stiffness_or_its_steps() {
    let model = weak_spring_with(
        "stiff",
        "stiffness: 1.0e7, zeta: 0.1",
        "stiffness: 1.0e15, zeta: 0.1",
    );
    let run = simulate(&model, "stiff", &["--rpm", "1000"]);
    assert!(matches!(run.code, Some(1 | 2)), "{run:?}");
    let reason = run.stderr.trim_end();
    assert_eq!(reason.lines().count(), 1, "{run:?}");
    assert!(
        reason.contains("stiffness") || reason.contains("step"),
        "{reason}"
    );
    assert!(!run.stderr.contains("panicked"), "{run:?}");
}

#[test]
fn a_sweep_at_1e_300_rpm_fails_its_variant_at_once() {
    let out = scratch("sweep-slow").join("out");
    let run = nbm(&[
        "sweep",
        &example("weak_spring"),
        "--rpm",
        "1e-300",
        "--out",
        out.to_str().unwrap(),
    ]);
    run.failed("1 of 1 variants failed");
    let all = format!("{}{}", run.stdout, run.stderr);
    assert!(all.contains("the run cannot progress"), "{run:?}");
}

#[test]
fn a_braking_motor_stalls_when_its_speed_reverses() {
    let model = weak_spring_with(
        "braking",
        "drive: { linear: { torque: 0.0, speed: 104.72, slope: 1000.0 } }",
        "drive: { constant: -20000.0 }",
    );
    let run = simulate(&model, "braking", &["--rpm", "1000", "--revs", "10"]);
    run.failed("the motor stalled: its speed reversed to");
}

#[test]
fn a_runaway_drive_ends_when_its_speed_passes_the_bound() {
    let model = weak_spring_with(
        "runaway",
        "drive: { linear: { torque: 0.0, speed: 104.72, slope: 1000.0 } }",
        "drive: { constant: 1.0e7 }",
    );
    let run = simulate(&model, "runaway", &["--rpm", "1000", "--revs", "1000"]);
    run.failed("the motor ran away: its speed reached");
    assert!(
        run.stderr.contains("more than 100 times the starting"),
        "{run:?}"
    );
}

#[test]
fn gen_alpha_at_a_step_of_1e3_is_refused_and_forced_claims_no_contact() {
    let args = ["--rpm", "1000", "--method", "gen-alpha", "--step", "1e3"];
    let run = simulate(&example("weak_spring"), "alpha", &args);
    run.rejected("the fixed step 1e3 s is above gen-alpha's resolution limit (two steps a period)");
    assert!(run.stderr.contains("Hz"), "{run:?}");
    let mut forced = args.to_vec();
    forced.push("--force");
    let run = simulate(&example("weak_spring"), "alpha-forced", &forced);
    assert_eq!(run.code, Some(0), "{run:?}");
    assert!(
        run.stderr.starts_with("warning: the fixed step 1e3 s"),
        "{run:?}"
    );
    assert!(!run.stdout.contains("contact kept"), "{}", run.stdout);
    assert!(
        !run.stdout.contains("every follower stays on its cam"),
        "{}",
        run.stdout
    );
    assert!(
        run.stdout
            .contains("the summary gives no verdict on contact: 1.00 integrator steps"),
        "{}",
        run.stdout
    );
}

#[test]
fn rk4_above_its_stability_limit_is_refused_and_forced_warns() {
    let args = ["--rpm", "1000", "--method", "rk4", "--step", "1e-4"];
    let run = simulate(&example("weak_spring"), "rk4", &args);
    run.rejected("the fixed step 1e-4 s is above rk4's stability limit");
    assert!(run.stderr.contains("--force"), "{run:?}");
    let mut forced = args.to_vec();
    forced.push("--force");
    let run = simulate(&example("weak_spring"), "rk4-forced", &forced);
    run.failed("the motion diverged");
    assert!(
        run.stderr.starts_with("warning: the fixed step 1e-4 s"),
        "{run:?}"
    );
    assert!(!run.stdout.contains("contact kept"), "{}", run.stdout);
}
