//! What a user can set, described once. Each setting (a solver parameter, a render setting,
//! the tool, the tank) is declared as one [`Setting`] next to the type whose field it sets:
//! its name, label, panel group, unit, default, valid and slider range, step, whether it is
//! whole or a choice, and the [`Effect`] a change needs. Validation, clamping, the panel's
//! specs, the share-link sanitizer and the settings table in docs/SETTINGS.md are all derived from these
//! declarations; `app::registry::registry` lists every one of them.

mod named;
mod range;
mod setting;
mod toggle;
mod value;

pub use range::Range;
pub use setting::{choice, colour, number, Effect, Kind, Number, Setting};
pub use toggle::Toggle;
pub use value::{clamp_notice, either, grouped, shorten, shortest, SettingError, Value};

pub(crate) use named::named;
