//! What dnf-composer element names mean in the files the authors' NEAT code wrote:
//! `nf K` is field K, `gk K` / `mhk K` its self-kernel, `gk cg S - T N` / `mhk cg S - T N` the
//! coupling from S to T with innovation N.

/// The two kernel kinds, as the name prefix and the element kind both tell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum KernelKind {
    /// `gk`, element kind "gauss kernel".
    Gauss,
    /// `mhk`, element kind "mexican hat kernel".
    MexicanHat,
}

impl KernelKind {
    /// The name prefix.
    pub(crate) fn prefix(self) -> &'static str {
        match self {
            KernelKind::Gauss => "gk",
            KernelKind::MexicanHat => "mhk",
        }
    }
}

/// What a kernel's name says it connects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum KernelRole {
    /// Self-interaction of the field with this id.
    SelfOf(u32),
    /// Coupling between fields, with its innovation number.
    Coupling {
        source: u32,
        target: u32,
        innovation: u64,
    },
}

/// The field id of a neural field named `nf K`.
pub(crate) fn field_id(name: &str) -> Option<u32> {
    match name.split_whitespace().collect::<Vec<_>>().as_slice() {
        ["nf", id] => number(id),
        _ => None,
    }
}

/// Reads a kernel name, given the kind its element declares.
pub(crate) fn kernel_role(name: &str, kind: KernelKind) -> Result<KernelRole, String> {
    let words: Vec<&str> = name.split_whitespace().collect();
    let expected = || {
        let p = kind.prefix();
        format!("cannot read the kernel name `{name}`: expected `{p} K` for the self-kernel of field K, or `{p} cg S - T N` for the coupling from field S to field T with innovation N")
    };
    let role = match words.as_slice() {
        [prefix, field] if *prefix == kind.prefix() => number(field).map(KernelRole::SelfOf),
        [prefix, "cg", s, "-", t, n] if *prefix == kind.prefix() => {
            match (number(s), number(t), number(n)) {
                (Some(source), Some(target), Some(innovation)) => Some(KernelRole::Coupling {
                    source,
                    target,
                    innovation,
                }),
                _ => None,
            }
        }
        _ => None,
    };
    role.ok_or_else(expected)
}

/// A plain decimal number (no sign), so that names like `nf +1` or `nf 0x1` are not accepted.
fn number<T: std::str::FromStr>(word: &str) -> Option<T> {
    if word.bytes().all(|b| b.is_ascii_digit()) {
        word.parse().ok()
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_names_of_the_authors_files() {
        assert_eq!(field_id("nf 5"), Some(5));
        assert_eq!(field_id("nf"), None);
        assert_eq!(field_id("nf x"), None);
        assert_eq!(
            kernel_role("gk 3", KernelKind::Gauss),
            Ok(KernelRole::SelfOf(3))
        );
        assert_eq!(
            kernel_role("mhk 1", KernelKind::MexicanHat),
            Ok(KernelRole::SelfOf(1))
        );
        assert_eq!(
            kernel_role("gk cg 1 - 4 34", KernelKind::Gauss),
            Ok(KernelRole::Coupling {
                source: 1,
                target: 4,
                innovation: 34
            })
        );
        assert!(kernel_role("mhk 1", KernelKind::Gauss).is_err());
        assert!(kernel_role("gk cg 1 4 34", KernelKind::Gauss).is_err());
        assert!(kernel_role("gk cg 1 - 4 -3", KernelKind::Gauss).is_err());
        assert!(kernel_role("", KernelKind::Gauss).is_err());
    }
}
