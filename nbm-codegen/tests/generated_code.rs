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
