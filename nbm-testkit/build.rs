//! `nbm_model!` takes descriptor paths relative to `NBM_MANIFEST_DIR` when it is set, else to
//! `CARGO_MANIFEST_DIR`. The root package's UI test sets `NBM_MANIFEST_DIR` to the root for
//! everything trybuild compiles, this crate too (a dev-dependency of the root): pinning it here
//! keeps the test models' paths relative to this crate in every build.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let here = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    println!("cargo:rustc-env=NBM_MANIFEST_DIR={here}");
}
