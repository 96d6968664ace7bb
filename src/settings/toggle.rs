use super::named;

named! {
    /// A setting that is on or off.
    pub enum Toggle("switch", default Off) {
        Off => "off",
        On => "on",
    }
}

impl Toggle {
    pub fn on(self) -> bool {
        self == Toggle::On
    }

    pub fn of(on: bool) -> Self {
        if on {
            Toggle::On
        } else {
            Toggle::Off
        }
    }
}
