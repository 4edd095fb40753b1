//! Registry names as clap [`ValueEnum`]s: `--help` lists the possible values and
//! clap refuses an unknown name, listing the known ones (and the nearest).
use clap::ValueEnum;
use clap::builder::PossibleValue;
use std::sync::LazyLock;

macro_rules! registry_name {
    ($(#[$doc:meta])* $name:ident, $all:expr) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub struct $name(pub &'static str);

        impl ValueEnum for $name {
            fn value_variants<'a>() -> &'a [Self] {
                static ALL: LazyLock<Vec<$name>> =
                    LazyLock::new(|| $all.into_iter().map($name).collect());
                &ALL
            }

            fn to_possible_value(&self) -> Option<PossibleValue> {
                Some(PossibleValue::new(self.0))
            }
        }
    };
}

registry_name!(
    /// A glm-extract registry name (`glm_extract::names()`).
    ExtractorName,
    glm_extract::names().iter().copied()
);

registry_name!(
    /// A glm-slam matcher name (`glm_slam::MATCHER_NAMES`).
    MatcherName,
    glm_slam::MATCHER_NAMES.iter().copied()
);
