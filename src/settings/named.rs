//! Enums whose variants have names (`"counting"`, `"screen-space"`): the names are declared
//! once, with the variants, and serve parsing, display, serde and the settings' options.

/// Declares an enum whose variants each have a name. `$what` is what a refusal calls it
/// ("unknown sort method …").
macro_rules! named {
    (
        $(#[$m:meta])*
        $vis:vis enum $ty:ident ($what:literal, default $default:ident) {
            $($(#[$vm:meta])* $variant:ident => $name:literal),+ $(,)?
        }
    ) => {
        $(#[$m])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        $vis enum $ty {
            $($(#[$vm])* $variant,)+
        }

        impl $ty {
            pub const ALL: &'static [$ty] = &[$($ty::$variant),+];
            pub const NAMES: &'static [&'static str] = &[$($name),+];
            pub const DEFAULT: $ty = $ty::$default;

            pub const fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name,)+
                }
            }

            pub fn names() -> Vec<&'static str> {
                Self::NAMES.to_vec()
            }

            /// A setting choosing among these names, `self` by default.
            pub const fn choice(
                self,
                name: &'static str,
                label: &'static str,
                group: &'static str,
            ) -> $crate::settings::Setting {
                $crate::settings::choice(name, label, group, self.name(), Self::names)
            }

            /// The variant called `text`, or a refusal listing the names.
            pub fn parse(text: &str) -> Result<Self, $crate::settings::SettingError> {
                Self::ALL.iter().copied().find(|v| v.name() == text).ok_or_else(|| {
                    $crate::settings::SettingError::UnknownOption {
                        what: $what.into(),
                        got: text.into(),
                        options: Self::names(),
                    }
                })
            }
        }

        impl Default for $ty {
            fn default() -> Self {
                Self::DEFAULT
            }
        }

        impl std::str::FromStr for $ty {
            type Err = $crate::settings::SettingError;
            fn from_str(text: &str) -> Result<Self, Self::Err> {
                Self::parse(text)
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl serde::Serialize for $ty {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }

        impl<'de> serde::Deserialize<'de> for $ty {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let text = <std::borrow::Cow<'de, str>>::deserialize(d)?;
                Self::parse(&text).map_err(serde::de::Error::custom)
            }
        }
    };
}
pub(crate) use named;

#[cfg(test)]
mod tests {
    named!(enum Shape("shape", default Square) { Round => "round", Square => "square", Flat => "flat" });

    #[test]
    fn names_round_trip_through_text_and_serde() {
        for s in Shape::ALL {
            assert_eq!(Shape::parse(s.name()), Ok(*s));
            let json = serde_json::to_string(s).unwrap();
            assert_eq!(serde_json::from_str::<Shape>(&json).unwrap(), *s);
        }
        assert_eq!(Shape::default(), Shape::Square);
        let e = Shape::parse("oval").unwrap_err().to_string();
        assert_eq!(e, "unknown shape \"oval\": use round, square or flat");
        assert!(serde_json::from_str::<Shape>("\"oval\"").is_err());
    }

    #[test]
    fn a_choice_offers_every_name_and_defaults_to_its_variant() {
        let setting = Shape::Flat.choice("shape", "Shape", "Test");
        match setting.kind {
            crate::settings::Kind::Choice { default, options } => {
                assert_eq!(default, "flat");
                assert_eq!(options(), ["round", "square", "flat"]);
            }
            kind => panic!("not a choice: {kind:?}"),
        }
        assert_eq!(
            (setting.name, setting.label, setting.group),
            ("shape", "Shape", "Test")
        );
    }
}
