//! Enums a flag takes: every value, each with one name, which `Display` prints and `FromStr`
//! parses back. The command line lists `ALL` in `--help` and prints defaults through
//! `Display`, so the names live once, next to each enum.

use std::fmt::Display;

/// An enum with a fixed set of values, each printed (`Display`) as the name that parses back
/// to it (`FromStr`).
pub trait Named: Copy + PartialEq + Display + 'static {
    /// Every value, in the order `--help` lists them.
    const ALL: &'static [Self];
}

/// The value whose name is `name`.
pub fn find<T: Named>(name: &str) -> Option<T> {
    T::ALL.iter().copied().find(|v| v.to_string() == name)
}

/// Every name, in `ALL`'s order.
pub fn names<T: Named>() -> Vec<String> {
    T::ALL.iter().map(ToString::to_string).collect()
}

/// The names for an error message: "a, b or c".
pub fn one_of<T: Named>() -> String {
    let names = names::<T>();
    match names.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    }
}

/// The usage error of a name that is none of `T`'s: "--flag must be a, b or c, got 'x'".
pub fn unknown<T: Named>(flag: &str, got: &str) -> String {
    format!("{flag} must be {}, got '{got}'", one_of::<T>())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Clone, Copy, PartialEq, Debug)]
    enum Abc {
        A,
        B,
        C,
    }

    impl Display for Abc {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str(match self {
                Abc::A => "a",
                Abc::B => "b",
                Abc::C => "c",
            })
        }
    }

    impl Named for Abc {
        const ALL: &'static [Abc] = &[Abc::A, Abc::B, Abc::C];
    }

    #[test]
    fn names_are_found_and_listed() {
        assert_eq!(find::<Abc>("b"), Some(Abc::B));
        assert_eq!(find::<Abc>("B"), None);
        assert_eq!(one_of::<Abc>(), "a, b or c");
        assert_eq!(unknown::<Abc>("--abc", "d"), "--abc must be a, b or c, got 'd'");
    }
}
