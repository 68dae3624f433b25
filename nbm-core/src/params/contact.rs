//! The contact law of each cam (docs/model.md, "Contact"): `contact` of its branch's override,
//! else of `branch`, else the default law.

use super::resolve::{join, named, Resolver};
use super::spec::ParamsSpec;
use crate::layout::Layout;
use crate::values::ContactLaw;

impl Resolver<'_> {
    /// The contact law of the cam of branch `branch`; `None` (reported at the key) when the name
    /// given is no law's. The message names no branch: a default's name is reported once, for
    /// every branch it applies to.
    pub(super) fn contact(&mut self, branch: usize) -> Option<ContactLaw> {
        let sources = [
            (
                self.override_of(branch).and_then(|b| b.contact.as_deref()),
                join(&[], &["branches", &branch.to_string(), "contact"]),
            ),
            (
                self.spec.branch.as_ref().and_then(|b| b.contact.as_deref()),
                join(&[], &["branch", "contact"]),
            ),
        ];
        let Some((name, path)) = sources
            .into_iter()
            .find_map(|(name, path)| Some((name?, path)))
        else {
            return Some(ContactLaw::default());
        };
        named(&ContactLaw::ALL, name, ContactLaw::as_str)
            .map_err(|names| {
                self.invalid(
                    path,
                    format!("unknown contact law `{name}`; the contact laws are: {names}"),
                )
            })
            .ok()
    }
}

/// The contact law of every cam of `layout`, in cam order. `None` when a `contact` names no law:
/// [`super::resolve()`] reports that, with every other fault of the mapping.
pub fn contact_laws(spec: &ParamsSpec, layout: &Layout) -> Option<Vec<ContactLaw>> {
    let mut resolver = Resolver::new(spec, layout);
    layout
        .cams
        .iter()
        .map(|cam| resolver.contact(cam.branch))
        .collect()
}
