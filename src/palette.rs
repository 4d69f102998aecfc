//! The one colour palette of railvib's charts and figures: the Okabe–Ito colours,
//! distinguishable with colour-vision deficiency (Okabe & Ito 2008, *Color Universal Design*;
//! docs/REFERENCES.md). The eighth colour is an olive instead of Okabe–Ito's yellow
//! `#f0e442`, which is too pale for lines on white.
//!
//! The study's figures take their curve colours from here, the wasm charts draw with them, and
//! the page reads [`CURVES`] through the binding (`palette()`); no colour is typed twice.

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Colour {
    /// Red, 0–255.
    pub r: u8,
    /// Green, 0–255.
    pub g: u8,
    /// Blue, 0–255.
    pub b: u8,
}

impl Colour {
    const fn rgb(r: u8, g: u8, b: u8) -> Colour {
        Colour { r, g, b }
    }

    /// `#rrggbb`, lower case.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
    }
}

/// Okabe–Ito blue `#0072b2`.
pub const BLUE: Colour = Colour::rgb(0x00, 0x72, 0xB2);
/// Okabe–Ito vermillion `#d55e00`.
pub const VERMILLION: Colour = Colour::rgb(0xD5, 0x5E, 0x00);
/// Okabe–Ito bluish green `#009e73`.
pub const BLUISH_GREEN: Colour = Colour::rgb(0x00, 0x9E, 0x73);
/// Okabe–Ito reddish purple `#cc79a7`.
pub const REDDISH_PURPLE: Colour = Colour::rgb(0xCC, 0x79, 0xA7);
/// Okabe–Ito orange `#e69f00`.
pub const ORANGE: Colour = Colour::rgb(0xE6, 0x9F, 0x00);
/// Black `#000000`.
pub const BLACK: Colour = Colour::rgb(0x00, 0x00, 0x00);
/// Okabe–Ito sky blue `#56b4e9`.
pub const SKY_BLUE: Colour = Colour::rgb(0x56, 0xB4, 0xE9);
/// Olive `#999933`, in place of Okabe–Ito's yellow.
pub const OLIVE: Colour = Colour::rgb(0x99, 0x99, 0x33);

/// The curve colours in the order charts hand them out (the eight wheels by index, the
/// channels of a chart by position).
pub const CURVES: [Colour; 8] = [
    BLUE,
    VERMILLION,
    BLUISH_GREEN,
    REDDISH_PURPLE,
    ORANGE,
    BLACK,
    SKY_BLUE,
    OLIVE,
];

/// The sequential scale of the heat maps, low to high: the viridis colour map (van der Walt &
/// Smith 2015, matplotlib), perceptually uniform and readable with colour-vision deficiency,
/// sampled at nine stops.
pub const SEQUENTIAL: [Colour; 9] = [
    Colour::rgb(0x44, 0x01, 0x54),
    Colour::rgb(0x47, 0x2d, 0x7b),
    Colour::rgb(0x3b, 0x52, 0x8b),
    Colour::rgb(0x2c, 0x72, 0x8e),
    Colour::rgb(0x21, 0x91, 0x8c),
    Colour::rgb(0x28, 0xae, 0x80),
    Colour::rgb(0x5e, 0xc9, 0x62),
    Colour::rgb(0xad, 0xdc, 0x30),
    Colour::rgb(0xfd, 0xe7, 0x25),
];

/// The colour of `t` (0 low, 1 high, clamped) on [`SEQUENTIAL`], linear between its stops.
pub fn sequential(t: f64) -> Colour {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (SEQUENTIAL.len() - 1) as f64;
    let k = (x.floor() as usize).min(SEQUENTIAL.len() - 2);
    let f = x - k as f64;
    let (a, b) = (SEQUENTIAL[k], SEQUENTIAL[k + 1]);
    let mix = |p: u8, q: u8| (p as f64 + f * (q as f64 - p as f64)).round() as u8;
    Colour::rgb(mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_curve_colours_are_okabe_ito_with_an_olive() {
        // Truth: the RGB values Okabe & Ito (2008) give for their colours (0–255), typed here.
        let hex: Vec<String> = CURVES.iter().map(|c| c.hex()).collect();
        assert_eq!(
            hex,
            [
                "#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#000000", "#56b4e9",
                "#999933"
            ]
        );
    }

    #[test]
    fn the_sequential_scale_runs_from_viridis_first_to_last_stop() {
        // Truth: viridis begins at #440154 and ends at #fde725 (matplotlib's _cm_listed).
        assert_eq!(sequential(0.0).hex(), "#440154");
        assert_eq!(sequential(1.0).hex(), "#fde725");
        assert_eq!(sequential(0.5).hex(), "#21918c");
        assert_eq!(sequential(f64::NAN), sequential(0.0));
        assert_eq!(sequential(2.0), sequential(1.0));
    }
}
