//! Contact sheets: a sequence's frames side by side on one picture, each downscaled to a
//! tile at most [`MAX_TILE_WIDTH`] pixels wide (its aspect kept) with its frame number in
//! its lower-left corner, in rows of `ceil(sqrt(n))`, [`GAP`] pixels apart on a dark grey
//! ground (what `montage -geometry +4+4 -background '#202020'` made in
//! `scripts/screenshots.sh`). A sheet shows at most [`MAX_FRAMES`] frames, evenly spaced
//! ([`sheet_frames`]). `lookdev turntable` writes one of its frames.

use image::{Rgba, RgbaImage, imageops};

/// The widest a tile gets, pixels.
pub const MAX_TILE_WIDTH: u32 = 256;

/// Pixels between tiles and round the edge.
pub const GAP: u32 = 4;

/// The most frames a sheet shows.
pub const MAX_FRAMES: u32 = 64;

/// The frames of `0..count` a sheet shows: all of them up to [`MAX_FRAMES`], else every
/// `ceil(count / MAX_FRAMES)`-th from the first.
pub fn sheet_frames(count: u32) -> Vec<u32> {
    let step = count.div_ceil(MAX_FRAMES).max(1);
    (0..count).step_by(step as usize).collect()
}

/// The ground between the tiles.
const BACKGROUND: Rgba<u8> = Rgba([0x20, 0x20, 0x20, 0xff]);

/// The tile size of `width` x `height` frames.
pub fn tile_size((width, height): (u32, u32)) -> (u32, u32) {
    let tile_width = width.clamp(1, MAX_TILE_WIDTH);
    let tile_height = ((u64::from(height) * u64::from(tile_width)) as f64 / f64::from(width.max(1))).round() as u32;
    (tile_width, tile_height.max(1))
}

/// Columns and rows of a sheet of `count` tiles.
pub fn grid(count: u32) -> (u32, u32) {
    let columns = (f64::from(count.max(1))).sqrt().ceil() as u32;
    (columns, count.max(1).div_ceil(columns))
}

/// The sheet of `frames` (number, picture; all of one size, or already tiles of
/// [`tile_size`]), in the order given.
pub fn contact_sheet(frames: &[(u32, RgbaImage)]) -> RgbaImage {
    let size = frames.first().map_or((1, 1), |(_, f)| f.dimensions());
    let (tile_width, tile_height) = tile_size(size);
    let (columns, rows) = grid(frames.len() as u32);
    let mut sheet = RgbaImage::from_pixel(
        columns * tile_width + (columns + 1) * GAP,
        rows * tile_height + (rows + 1) * GAP,
        BACKGROUND,
    );
    for (i, (number, frame)) in frames.iter().enumerate() {
        let (column, row) = (i as u32 % columns, i as u32 / columns);
        let mut tile = if frame.dimensions() == (tile_width, tile_height) {
            frame.clone()
        } else {
            imageops::resize(frame, tile_width, tile_height, imageops::FilterType::Triangle)
        };
        label(&mut tile, *number);
        let (x, y) = (GAP + column * (tile_width + GAP), GAP + row * (tile_height + GAP));
        imageops::overlay(&mut sheet, &tile, i64::from(x), i64::from(y));
    }
    sheet
}

/// 3 x 5 pixel digits, one row of three bits per line, top first.
const DIGITS: [[u8; 5]; 10] = [
    [0b111, 0b101, 0b101, 0b101, 0b111],
    [0b010, 0b110, 0b010, 0b010, 0b111],
    [0b111, 0b001, 0b111, 0b100, 0b111],
    [0b111, 0b001, 0b011, 0b001, 0b111],
    [0b101, 0b101, 0b111, 0b001, 0b001],
    [0b111, 0b100, 0b111, 0b001, 0b111],
    [0b111, 0b100, 0b111, 0b101, 0b111],
    [0b111, 0b001, 0b010, 0b010, 0b010],
    [0b111, 0b101, 0b111, 0b101, 0b111],
    [0b111, 0b101, 0b111, 0b001, 0b111],
];

/// `number` in white on a black box in the tile's lower-left corner (digits two pixels to a
/// dot, where the tile is big enough to hold them).
fn label(tile: &mut RgbaImage, number: u32) {
    const SCALE: u32 = 2;
    let text = number.to_string();
    let (width, height) = ((text.len() as u32 * 4 + 1) * SCALE, 7 * SCALE);
    if tile.width() < width || tile.height() < height {
        return;
    }
    let top = tile.height() - height;
    for y in 0..height {
        for x in 0..width {
            tile.put_pixel(x, top + y, Rgba([0, 0, 0, 255]));
        }
    }
    for (i, digit) in text.bytes().map(|b| usize::from(b - b'0')).enumerate() {
        for (line, bits) in DIGITS[digit].iter().enumerate() {
            for column in 0..3u32 {
                if bits & (0b100 >> column) == 0 {
                    continue;
                }
                let (x0, y0) = ((1 + i as u32 * 4 + column) * SCALE, top + (1 + line as u32) * SCALE);
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    tile.put_pixel(x0 + dx, y0 + dy, Rgba([255, 255, 255, 255]));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiles_sit_in_a_grid_with_their_numbers() {
        assert_eq!(grid(8), (3, 3));
        assert_eq!(grid(36), (6, 6));
        assert_eq!(grid(2), (2, 1));
        assert_eq!(tile_size((128, 72)), (128, 72));
        assert_eq!(tile_size((1280, 720)), (256, 144));
        assert_eq!(sheet_frames(8), (0..8).collect::<Vec<_>>());
        assert_eq!(sheet_frames(64).len(), 64);
        let many = sheet_frames(3600);
        assert_eq!((many.len(), many[1], many[many.len() - 1]), (64, 57, 3591));
        let frames: Vec<(u32, RgbaImage)> =
            (0..8).map(|n| (n, RgbaImage::from_pixel(128, 72, Rgba([200, 100, 50, 255])))).collect();
        let sheet = contact_sheet(&frames);
        assert_eq!(sheet.dimensions(), (3 * 128 + 4 * GAP, 3 * 72 + 4 * GAP));
        // A tile's middle is the frame's colour, the ninth cell is empty ground.
        assert_eq!(*sheet.get_pixel(GAP + 64, GAP + 36), Rgba([200, 100, 50, 255]));
        assert_eq!(*sheet.get_pixel(3 * GAP + 2 * 128 + 64, 3 * GAP + 2 * 72 + 36), BACKGROUND);
        // Frame 7's number: white dots inside its black box.
        let (x0, y0) = (3 * GAP + 128, 3 * GAP + 2 * 72);
        let corner: Vec<Rgba<u8>> = (y0 + 72 - 14..y0 + 72)
            .flat_map(|y| (x0..x0 + 10).map(move |x| (x, y)))
            .map(|(x, y)| *sheet.get_pixel(x, y))
            .collect();
        assert!(corner.contains(&Rgba([255, 255, 255, 255])) && corner.contains(&Rgba([0, 0, 0, 255])));
    }
}
