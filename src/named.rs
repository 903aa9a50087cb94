//! Settings picked by name (issue #14: the CLI in the binary): `--moves forward3`,
//! `"moves": "forward3"` in a config file or a report. The library lists each value with its
//! name and a line of help ([`Named`]); the command line (a module of the binary, the only
//! part that depends on clap) offers them from that list.

/// A setting picked by name: every value with its name and a line of help, in the order a
/// help text lists them.
pub trait Named: Copy + PartialEq + Send + Sync + 'static {
    /// Every value, its name and its help (the variant's doc comment).
    const VALUES: &'static [(Self, &'static str, &'static str)];

    /// The value's name.
    fn name(self) -> &'static str {
        Self::VALUES
            .iter()
            .find(|v| v.0 == self)
            .map_or("", |v| v.1)
    }

    /// The value of this name, if any.
    fn from_name(name: &str) -> Option<Self> {
        Self::VALUES.iter().find(|v| v.1 == name).map(|v| v.0)
    }
}

/// An enum of settings and its [`Named`] list from one definition: each variant's name
/// follows `=`, its doc comment is its help.
macro_rules! named_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            $(
                $(#[doc = $doc:literal])*
                $variant:ident = $text:literal,
            )*
        }
    ) => {
        $(#[$meta])*
        $vis enum $name {
            $(
                $(#[doc = $doc])*
                $variant,
            )*
        }

        impl $crate::named::Named for $name {
            const VALUES: &'static [(Self, &'static str, &'static str)] =
                &[$(($name::$variant, $text, concat!($($doc),*))),*];
        }
    };
}
pub(crate) use named_enum;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::Moves;
    use crate::planner::haco::{Algo, ChoiceRule, Heuristic};

    /// The names are the ones the JSON reports use (serde's), so a flag's value and the
    /// report's string never differ.
    fn same_as_serde<T: Named + serde::Serialize + std::fmt::Debug>() {
        for &(v, name, help) in T::VALUES {
            assert_eq!(serde_json::to_value(v).unwrap(), name);
            assert_eq!(T::from_name(name), Some(v));
            assert_eq!(v.name(), name);
            assert!(!help.trim().is_empty(), "{name} has no help");
        }
    }

    #[test]
    fn every_name_is_the_reports_and_has_help() {
        same_as_serde::<Moves>();
        same_as_serde::<Algo>();
        same_as_serde::<ChoiceRule>();
        same_as_serde::<Heuristic>();
        same_as_serde::<crate::planner::haco::AreaShape>();
        same_as_serde::<crate::runs::scenario::Replan>();
        assert_eq!(Moves::from_name("sideways"), None);
    }
}
