//! How a line looks: colour (a fixed per-joint palette) and dash pattern.

/// An sRGB colour, 8 bits per channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

/// The colour of joint 1 to 16, in that order, used by every figure of the project so that a
/// joint keeps its colour from one figure to the next; joints beyond 16 take the colours
/// again from the start ([`joint_colour`]).
///
/// Joints 1 to 8 are the first eight colours of the Tableau 10 palette (matplotlib's default
/// cycle): mutually distinct, dark enough to read as thin lines on white, and familiar to
/// readers of scientific plots. Joints 9 and 10 are Tableau 10's last two, 11 to 16 the dark
/// row of d3's category20b and category20c (for long chains).
pub const JOINT_PALETTE: [Rgb; 16] = [
    Rgb(0x1f, 0x77, 0xb4), // joint 1: blue
    Rgb(0xff, 0x7f, 0x0e), // joint 2: orange
    Rgb(0x2c, 0xa0, 0x2c), // joint 3: green
    Rgb(0xd6, 0x27, 0x28), // joint 4: red
    Rgb(0x94, 0x67, 0xbd), // joint 5: purple
    Rgb(0x8c, 0x56, 0x4b), // joint 6: brown
    Rgb(0xe3, 0x77, 0xc2), // joint 7: pink
    Rgb(0x7f, 0x7f, 0x7f), // joint 8: grey
    Rgb(0xa8, 0xa9, 0x1c), // joint 9: olive (Tableau's bcbd22, darkened for contrast)
    Rgb(0x17, 0xbe, 0xcf), // joint 10: cyan
    Rgb(0x39, 0x3b, 0x79), // joint 11: navy
    Rgb(0x63, 0x79, 0x39), // joint 12: moss
    Rgb(0x8c, 0x6d, 0x31), // joint 13: ochre
    Rgb(0x84, 0x3c, 0x39), // joint 14: maroon
    Rgb(0x7b, 0x41, 0x73), // joint 15: plum
    Rgb(0x31, 0x82, 0xbd), // joint 16: steel blue
];

/// The palette colour of 1-based joint `joint` (joint 17 takes joint 1's colour, and so on),
/// or `None` for joint 0.
pub fn joint_colour(joint: usize) -> Option<Rgb> {
    joint
        .checked_sub(1)
        .map(|i| JOINT_PALETTE[i % JOINT_PALETTE.len()])
}

/// Nine evenly spaced samples of the viridis colour map (van der Walt and Smith, matplotlib),
/// from dark purple (0) to yellow (1).
const VIRIDIS: [Rgb; 9] = [
    Rgb(0x44, 0x01, 0x54),
    Rgb(0x47, 0x2d, 0x7b),
    Rgb(0x3b, 0x52, 0x8b),
    Rgb(0x2c, 0x72, 0x8e),
    Rgb(0x21, 0x90, 0x8c),
    Rgb(0x27, 0xad, 0x81),
    Rgb(0x5d, 0xc8, 0x63),
    Rgb(0xaa, 0xdc, 0x32),
    Rgb(0xfd, 0xe7, 0x25),
];

/// Fraction of the viridis map that ordered series use: the last, yellowest part has too
/// little contrast against a white background to read as a thin line.
const VIRIDIS_USABLE: f64 = 0.85;

/// The colour of the `index`-th of `count` ordered series (for instance the ten instants of one
/// swimming period): evenly spaced along the legible part of viridis, so that neighbours in
/// the sequence have neighbouring colours and the order can be read from the colours.
pub fn sequence_colour(index: usize, count: usize) -> Rgb {
    let t = if count <= 1 {
        0.0
    } else {
        VIRIDIS_USABLE * index.min(count - 1) as f64 / (count - 1) as f64
    };
    let pos = t * (VIRIDIS.len() - 1) as f64;
    // `pos` lies in [0, 8 × 0.85], so `floor` is a valid index below the last sample.
    let i = (pos.floor() as usize).min(VIRIDIS.len() - 2);
    let f = pos - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let mix = |p: u8, q: u8| (f64::from(p) + f * (f64::from(q) - f64::from(p))).round() as u8;
    Rgb(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Which colour a series is drawn in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Colour {
    /// Chosen by the figure: in a [`crate::Figure`] panel the `k`-th automatically coloured
    /// series gets joint `k`'s colour; in a [`crate::ShapePlot`] the series get ordered colours
    /// (see [`sequence_colour`]).
    #[default]
    Auto,
    /// The fixed colour of 1-based joint `n` (see [`JOINT_PALETTE`]); drawing fails with
    /// [`crate::FigureError::UnknownJoint`] for joint 0.
    Joint(usize),
    /// An explicit sRGB colour.
    Rgb(Rgb),
}

/// The dash pattern of a line.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Dash {
    /// A continuous line: by convention the measured or simulated ("actual") quantity.
    #[default]
    Solid,
    /// A dashed line: by convention the commanded ("desired") quantity or a second model.
    Dashed,
}

/// The full appearance of one line.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LineStyle {
    /// The line's colour.
    pub colour: Colour,
    /// The line's dash pattern.
    pub dash: Dash,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joints_have_distinct_colours_up_to_sixteen_then_repeat() {
        for j in 1..=16 {
            assert_eq!(joint_colour(j), Some(JOINT_PALETTE[j - 1]));
        }
        assert_eq!(joint_colour(0), None);
        assert_eq!(joint_colour(17), Some(JOINT_PALETTE[0]));
        assert_eq!(joint_colour(40), Some(JOINT_PALETTE[7]));
        for (a, first) in JOINT_PALETTE.iter().enumerate() {
            for second in &JOINT_PALETTE[a + 1..] {
                assert_ne!(first, second);
            }
        }
    }

    #[test]
    fn palette_is_legible_on_white() {
        // Relative luminance (WCAG 2, sRGB linearised) of every joint colour must leave a
        // contrast ratio of at least 2:1 against white (luminance 1), else a 2 px line fades
        // into the background. The lightest, orange and pink, have about 2.5:1 (hand-computed:
        // orange's luminance is 0.2126 + 0.7152 × 0.212 + 0.0722 × 0.004 = 0.365).
        let linear = |c: u8| {
            let s = f64::from(c) / 255.0;
            if s <= 0.04045 {
                s / 12.92
            } else {
                ((s + 0.055) / 1.055).powf(2.4)
            }
        };
        for c in JOINT_PALETTE {
            let l = 0.2126 * linear(c.0) + 0.7152 * linear(c.1) + 0.0722 * linear(c.2);
            let contrast = 1.05 / (l + 0.05);
            assert!(contrast >= 2.0, "{c:?} has contrast {contrast:.2}");
        }
    }

    #[test]
    fn sequence_runs_from_dark_purple_along_viridis() {
        // First of several is viridis(0) exactly; a lone series also takes it.
        assert_eq!(sequence_colour(0, 10), VIRIDIS[0]);
        assert_eq!(sequence_colour(0, 1), VIRIDIS[0]);
        // The last of 9 sits at t = 0.85, i.e. between samples 6 (t = 0.75) and 7 (t = 0.875),
        // 80 % of the way: 0x5d + 0.8 (0xaa − 0x5d) = 154.6 → 155,
        // 0xc8 + 0.8 (0xdc − 0xc8) = 216, 0x63 + 0.8 (0x32 − 0x63) = 59.8 → 60.
        assert_eq!(sequence_colour(8, 9), Rgb(155, 216, 60));
        // Neighbours differ, so ten instants stay distinguishable.
        for i in 0..9 {
            assert_ne!(sequence_colour(i, 10), sequence_colour(i + 1, 10));
        }
    }
}
