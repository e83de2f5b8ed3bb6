//! The parts' colours (linear-ish RGB, cycled by part index): the app draws with them and the
//! exports write them, so a character looks the same everywhere.

pub const PART_PALETTE: [[f32; 3]; 8] = [
    [0.93, 0.55, 0.36],
    [0.45, 0.72, 0.42],
    [0.40, 0.58, 0.88],
    [0.90, 0.78, 0.35],
    [0.78, 0.47, 0.80],
    [0.38, 0.78, 0.78],
    [0.85, 0.45, 0.52],
    [0.62, 0.62, 0.66],
];

/// The colour of part `index` (back to front).
pub fn part_color(index: usize) -> [f32; 3] {
    PART_PALETTE[index % PART_PALETTE.len()]
}
