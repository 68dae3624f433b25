//! `generated_code` shows what the macro generates, and reports bad input as errors.

use std::path::Path;

use nbm_codegen::{generated_code, GeneratedCodeError};
use quote::quote;

const CAMSHAFT16: &str = include_str!("../../examples/models/camshaft16.yaml");

#[test]
fn the_code_is_the_macro_expansion_of_the_descriptor_file_without_its_tracking() {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let tokens = r#"pub struct Camshaft16 = "examples/models/camshaft16.yaml";"#
        .parse()
        .expect("the macro input is tokens");
    let expansion = nbm_codegen::expand(tokens, &workspace);
    let mut file: syn::File = syn::parse2(expansion).expect("the expansion is Rust items");
    // The file form's first item makes cargo track the file, read relative to the manifest dir.
    let tracking = file.items.remove(0);
    let path = workspace.join("examples/models/camshaft16.yaml");
    let path = path.to_str().expect("the path is UTF-8");
    let expected = quote! { const _: &[u8] = ::core::include_bytes!(#path); };
    assert_eq!(quote!(#tracking).to_string(), expected.to_string());

    let code = generated_code("Camshaft16", CAMSHAFT16).expect("the descriptor is valid");
    assert_eq!(code, prettyplease::unparse(&file));
    // The descriptor's own complete params become the params' `Default`.
    assert!(code.contains("impl ::core::default::Default for Camshaft16Params {"));
}

#[test]
fn a_struct_name_that_is_no_identifier_is_an_error() {
    for name in ["", "two words", "struct", "9lives", "Model<5>"] {
        assert_eq!(
            generated_code(name, CAMSHAFT16),
            Err(GeneratedCodeError::StructName(name.to_owned())),
            "{name:?}"
        );
    }
}

#[test]
fn a_descriptor_that_does_not_compile_gives_every_error_at_its_line() {
    let descriptor = "de:\n  - [1, 1, 1]\n  - [0, 0, 1]\n  - [0, 1, 1]\n";
    let Err(GeneratedCodeError::Descriptor(errors)) = generated_code("Hanging", descriptor) else {
        panic!("a branch with S3 and no S2 is an error");
    };
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert_eq!(errors[0].line, 4);
    let message = GeneratedCodeError::Descriptor(errors).to_string();
    assert!(message.starts_with("4:"), "{message}");

    let Err(GeneratedCodeError::Descriptor(errors)) = generated_code("Broken", "de: [[1, 1]")
    else {
        panic!("a YAML syntax error is an error");
    };
    assert!(!errors.is_empty());
}

/// The items of the expansion of `nbm_model! { <input> }`, paths relative to `manifest_dir`.
fn expansion(input: &str, manifest_dir: &Path) -> Vec<String> {
    let tokens = input.parse().expect("the macro input is tokens");
    let expansion = nbm_codegen::expand(tokens, manifest_dir);
    let file: syn::File = syn::parse2(expansion).expect("the expansion is Rust items");
    file.items
        .iter()
        .map(|item| quote!(#item).to_string())
        .collect()
}

#[test]
fn a_lift_table_file_is_tracked_like_the_descriptor_and_its_errors_are_compile_errors() {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let items = expansion(
        r#"pub struct MeasuredLift = "examples/models/measured_lift.yaml";"#,
        &workspace,
    );
    let tracking = |file: &str| {
        let path = workspace.join("examples/models").join(file);
        let path = path.to_str().expect("the path is UTF-8");
        quote! { const _: &[u8] = ::core::include_bytes!(#path); }.to_string()
    };
    assert_eq!(
        items[..2],
        [
            tracking("measured_lift.yaml"),
            tracking("measured_lift.csv")
        ]
    );
    // The points are in the parameters' `Default`: the lift table is not read at run time.
    assert!(items.iter().any(|item| item.contains("LiftPoints")));

    let folder = std::env::temp_dir().join(format!("nbm-codegen-lift-{}", std::process::id()));
    std::fs::create_dir_all(&folder).unwrap();
    let descriptor =
        "de: [[1, 1], [0, 1], [0, 0]]\nparams:\n  branch:\n    cam: { table: { file: bad.csv } }\n";
    std::fs::write(folder.join("model.yaml"), descriptor).unwrap();
    std::fs::write(folder.join("bad.csv"), "0 0\n90 1\n180 x\n").unwrap();
    let items = expansion(r#"pub struct Bad = "model.yaml";"#, &folder);
    let error = quote! {
        ::core::compile_error! {
            "model.yaml:4:21: `branch.cam.table`: bad.csv:3:5: the lift `x` is not a number"
        }
    };
    assert_eq!(items[0], error.to_string());

    let code = nbm_codegen::generated_code_in("Bad", descriptor, Some(&folder));
    let Err(GeneratedCodeError::Descriptor(errors)) = code else {
        panic!("the lift table is wrong");
    };
    assert_eq!(
        errors[0].to_string(),
        "4:21: `branch.cam.table`: bad.csv:3:5: the lift `x` is not a number"
    );
}
