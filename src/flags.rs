//! The values flags take, declared once each. An enum a flag takes is written with
//! `choice!`: its values, each with its doc and the one name that `Display` prints and
//! `FromStr` parses back, its default, and the flag whose errors list the names. The value
//! parsers here turn those names, and numbers within a range, into clap's parsers, so that
//! `--help` lists the names and a bad value is a usage error (exit code 2) that says what
//! the flag takes.

use crate::error::Error;
use clap::builder::{PossibleValue, TypedValueParser};
use clap::error::ErrorKind;
use std::ffi::OsStr;
use std::fmt::Display;
use std::marker::PhantomData;
use std::str::FromStr;

/// An enum with a fixed set of values, each printed (`Display`) as the name that parses back
/// to it (`FromStr`).
pub trait Named: Copy + PartialEq + Display + 'static {
    /// Every value, in the order `--help` lists them.
    const ALL: &'static [Self];
}

/// Declares the enums flags take (see the module's doc), one or more:
/// `choice! { /// doc  pub enum Name for "--flag", default Variant { /// doc  Variant = "name", ... } ... }`.
#[macro_export]
macro_rules! choice {
    ($($(#[$meta:meta])* pub enum $name:ident for $flag:literal, default $default:ident {
        $($(#[doc = $doc:literal])* $variant:ident = $text:literal,)+
    })+) => {$(
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $name {
            $($(#[doc = $doc])* $variant,)+
        }

        impl $name {
            /// Every value, in the order `--help` lists them.
            pub const ALL: [$name; [$(stringify!($variant)),+].len()] = [$($name::$variant),+];

            /// The name the flag takes.
            pub fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text,)+
                }
            }
        }

        impl Default for $name {
            fn default() -> $name {
                $name::$default
            }
        }

        impl $crate::flags::Named for $name {
            const ALL: &'static [$name] = &$name::ALL;
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $name {
            type Err = $crate::error::Error;

            fn from_str(s: &str) -> std::result::Result<$name, $crate::error::Error> {
                $crate::flags::find(s)
                    .ok_or_else(|| $crate::error::Error::Usage($crate::flags::unknown::<$name>($flag, s)))
            }
        }
    )+};
}

/// Declares a flag of one or more words that one function parses together (`--solid baked 64`),
/// which clap's derive cannot (it parses each word on its own): the flag's `Args`, to
/// `#[command(flatten)]` into a struct of flags, with its id, its words' names, its default,
/// its heading and its help.
#[macro_export]
macro_rules! words_flag {
    ($type:ty, $id:literal, [$($word:literal),+], $default:literal, $heading:literal, $help:literal, $parse:path) => {
        impl clap::Args for $type {
            fn augment_args(cmd: clap::Command) -> clap::Command {
                let words = [$($word),+];
                cmd.arg(
                    clap::Arg::new($id)
                        .long($id)
                        .num_args(1..=words.len())
                        .value_names(words)
                        .default_value($default)
                        .help_heading($heading)
                        .help($help),
                )
            }

            fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
                <$type as clap::Args>::augment_args(cmd)
            }
        }

        impl clap::FromArgMatches for $type {
            fn from_arg_matches(matches: &clap::ArgMatches) -> Result<$type, clap::Error> {
                let words: Vec<String> = matches.get_many::<String>($id).into_iter().flatten().cloned().collect();
                $parse(&words).map_err(|e| clap::Error::raw(clap::error::ErrorKind::InvalidValue, format!("{e}\n")))
            }

            fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> Result<(), clap::Error> {
                *self = <$type as clap::FromArgMatches>::from_arg_matches(matches)?;
                Ok(())
            }
        }
    };
}

/// A struct of flags (clap's `Args`, `Settings` among them) from `args`
/// (`["--shadows", "pcss"]`), as the command line parses them; the error is clap's message.
pub fn parse<T: clap::Args + clap::FromArgMatches>(args: &[&str]) -> Result<T, String> {
    let command = T::augment_args(clap::Command::new("blinn").no_binary_name(true));
    let matches = command.try_get_matches_from(args).map_err(|e| e.to_string())?;
    T::from_arg_matches(&matches).map_err(|e| e.to_string())
}

/// What a struct of flags holds when no flag is given: each field's declared default,
/// through the same parsers, so that a default has one declaration.
pub fn defaults<T: clap::Args + clap::FromArgMatches>() -> T {
    // A default its own parser refuses is a mistake in the declaration, which the settings'
    // unit tests catch.
    parse(&[]).unwrap_or_else(|e| panic!("the declared defaults do not parse: {e}"))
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

/// A clap value parser from a function of the text and the flag's name, whose error is the
/// whole message (printed as clap prints its own, with the usage line after it).
#[derive(Clone)]
pub struct Parser<T> {
    parse: fn(&str, &str) -> Result<T, String>,
    names: Vec<&'static str>,
    value: PhantomData<T>,
}

impl<T> Parser<T> {
    /// From `parse(text, "--flag")`.
    pub fn new(parse: fn(&str, &str) -> Result<T, String>) -> Parser<T> {
        Parser { parse, names: Vec::new(), value: PhantomData }
    }
}

impl<T: Clone + Send + Sync + 'static> TypedValueParser for Parser<T> {
    type Value = T;

    fn parse_ref(&self, cmd: &clap::Command, arg: Option<&clap::Arg>, value: &OsStr) -> Result<T, clap::Error> {
        let flag = arg.and_then(clap::Arg::get_long).map_or_else(String::new, |long| format!("--{long}"));
        (self.parse)(&value.to_string_lossy(), &flag)
            .map_err(|message| clap::Error::raw(ErrorKind::InvalidValue, message).format(&mut cmd.clone()))
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        (!self.names.is_empty()).then(|| Box::new(self.names.iter().map(|&name| PossibleValue::new(name))) as _)
    }
}

/// The parser of one of a `choice!` enum's names; `--help` lists them.
pub fn enum_parser<T: Named + FromStr<Err = Error> + Send + Sync>() -> Parser<T> {
    // clap (without its `string` feature) takes only 'static names; the command is built a
    // few times per run, so these few bytes are leaked once each time.
    let names = names::<T>().into_iter().map(|n| &*Box::leak(n.into_boxed_str())).collect();
    Parser { parse: |text, _| text.parse::<T>().map_err(|e| e.to_string()), names, value: PhantomData }
}

/// The parser of a value with a `FromStr` of its own, whose error names the flag itself.
pub fn parsed<T: FromStr<Err = Error> + Clone + Send + Sync>() -> Parser<T> {
    Parser::new(|text, _| text.parse::<T>().map_err(|e| e.to_string()))
}

/// Numbers a flag may take: between `LO` and `HI` (inclusive), or for floats finite and
/// at least `LO` (HI = 0: no upper bound).
pub fn in_range<const LO: u32, const HI: u32>() -> Parser<u32> {
    let parse = |text: &str, flag: &str| match text.parse::<u32>() {
        Ok(v) if (LO..=HI).contains(&v) => Ok(v),
        _ => Err(format!("{flag} must be between {LO} and {HI}, got {text}")),
    };
    Parser::new(parse)
}

/// A finite number (positive when `POSITIVE`, as a distance or a size).
pub fn finite<const POSITIVE: bool>() -> Parser<f32> {
    let parse = |text: &str, flag: &str| match text.parse::<f32>() {
        Ok(v) if v.is_finite() && (!POSITIVE || v > 0.0) => Ok(v),
        _ if POSITIVE => Err(format!("{flag} must be a positive number, got {text}")),
        _ => Err(format!("{flag} must be a finite number, got {text}")),
    };
    Parser::new(parse)
}

/// A finite number, 0 or more.
pub fn non_negative() -> Parser<f32> {
    let parse = |text: &str, flag: &str| match text.parse::<f32>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("{flag} must be a finite number, 0 or more, got {text}")),
    };
    Parser::new(parse)
}

/// A fraction, 0 to 1.
pub fn fraction() -> Parser<f32> {
    Parser::new(|text, flag| match text.parse::<f32>() {
        Ok(v) if (0.0..=1.0).contains(&v) => Ok(v),
        _ => Err(format!("{flag} must be between 0 and 1, got {text}")),
    })
}

/// `on` or `off`.
pub fn on_off() -> Parser<bool> {
    let parse = |text: &str, flag: &str| match text {
        "on" => Ok(true),
        "off" => Ok(false),
        _ => Err(format!("{flag} must be on or off, got '{text}'")),
    };
    Parser { parse, names: vec!["on", "off"], value: PhantomData }
}

/// `N` comma-separated finite numbers, `1,2.5,-3`.
pub fn numbers<const N: usize>(text: &str) -> Option<[f32; N]> {
    let parts: Option<Vec<f32>> =
        text.split(',').map(|t| t.trim().parse::<f32>().ok().filter(|v| v.is_finite())).collect();
    parts?.try_into().ok()
}

/// Three comma-separated finite numbers, `1,2.5,-3` (`--eye`, `--ambient`); `NON_NEGATIVE`
/// for a colour.
pub fn vec3<const NON_NEGATIVE: bool>() -> Parser<glam::Vec3> {
    let parse = |text: &str, flag: &str| match numbers::<3>(text) {
        Some([x, y, z]) if !NON_NEGATIVE || [x, y, z].iter().all(|v| *v >= 0.0) => Ok(glam::Vec3::new(x, y, z)),
        _ if NON_NEGATIVE => {
            Err(format!("{flag} takes three finite numbers, 0 or more, like 0.1,0.1,0.2, got '{text}'"))
        }
        _ => Err(format!("{flag} takes three comma-separated finite numbers like 1,2.5,-3, got '{text}'")),
    };
    Parser::new(parse)
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::choice! {
        /// Three letters.
        pub enum Abc for "--abc", default B {
            /// The first.
            A = "a",
            B = "b",
            C = "c",
        }
    }

    #[test]
    fn names_are_found_and_listed() {
        assert_eq!(find::<Abc>("b"), Some(Abc::B));
        assert_eq!(find::<Abc>("B"), None);
        assert_eq!(Abc::default(), Abc::B);
        assert_eq!(Abc::C.to_string(), "c");
        assert_eq!(one_of::<Abc>(), "a, b or c");
        assert_eq!("d".parse::<Abc>().unwrap_err().to_string(), "--abc must be a, b or c, got 'd'");
    }

    #[test]
    fn the_parsers_take_what_they_say_and_name_the_flag_otherwise() {
        let arg = clap::Arg::new("x").long("x");
        let cmd = clap::Command::new("t").arg(arg.clone());
        let parse = |p: &Parser<u32>, text: &str| p.parse_ref(&cmd, Some(&arg), OsStr::new(text));
        assert_eq!(parse(&in_range::<2, 8>(), "8").unwrap(), 8);
        let err = parse(&in_range::<2, 8>(), "9").unwrap_err().to_string();
        assert!(err.contains("--x must be between 2 and 8, got 9"), "{err}");
        let f = |p: &Parser<f32>, text: &str| p.parse_ref(&cmd, Some(&arg), OsStr::new(text)).ok();
        assert_eq!((f(&finite::<true>(), "0"), f(&finite::<false>(), "0")), (None, Some(0.0)));
        assert_eq!((f(&non_negative(), "-1"), f(&finite::<false>(), "inf")), (None, None));
        let v = |p: &Parser<glam::Vec3>, text: &str| p.parse_ref(&cmd, Some(&arg), OsStr::new(text)).ok();
        assert_eq!(v(&vec3::<false>(), "1, -2,3"), Some(glam::Vec3::new(1.0, -2.0, 3.0)));
        assert_eq!((v(&vec3::<true>(), "1,-2,3"), v(&vec3::<false>(), "1,2")), (None, None));
        assert!(on_off().parse_ref(&cmd, Some(&arg), OsStr::new("on")).unwrap());
    }
}
