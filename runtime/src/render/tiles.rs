//! Rendering in tiles (PRMan's buckets): visibility and shading see one
//! rectangle of the image at a time, so the memory a render holds is
//! bounded by the tile, not the frame. Tiles run row-major in strips
//! that span the image's width; a finished strip is a band of whole rows,
//! ready to be written out ([`Strips`]).
//!
//! Tiles change nothing in the result: pixels and point ids are the
//! frame's, so a tiled render is bit-identical to one tile of the whole
//! frame.

use super::Image;
use std::ops::Range;

/// The most shading points (pixels times samples) one tile holds: about
/// 180 MB of hits and kernel inputs at once on either backend.
pub const POINTS_PER_TILE: usize = 1 << 19;

/// A rectangle of an image's pixels.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Window {
    pub columns: Range<usize>,
    pub rows: Range<usize>,
}

impl Window {
    /// Every pixel of a `width` x `height` image.
    pub fn full(width: usize, height: usize) -> Window {
        Window {
            columns: 0..width,
            rows: 0..height,
        }
    }

    /// The one pixel (x, y).
    pub fn pixel(x: usize, y: usize) -> Window {
        Window {
            columns: x..x + 1,
            rows: y..y + 1,
        }
    }

    pub fn width(&self) -> usize {
        self.columns.len()
    }

    pub fn height(&self) -> usize {
        self.rows.len()
    }

    /// The pixels of the window as frame pixel indices (row-major in a
    /// frame `frame_width` wide), in the window's row-major order.
    pub fn pixels(&self, frame_width: usize) -> impl Iterator<Item = (usize, usize, usize)> + '_ {
        self.rows.clone().flat_map(move |y| {
            self.columns
                .clone()
                .map(move |x| (x, y, y * frame_width + x))
        })
    }

    /// The frame position (x, y) of the window's `i`th pixel, row-major
    /// (what [`Window::pixels`] yields `i`th; the inverse of
    /// [`Window::local`]).
    pub fn position(&self, i: usize) -> (usize, usize) {
        let w = self.width();
        (self.columns.start + i % w, self.rows.start + i / w)
    }

    /// Where frame pixel `pixel` lies in the window's row-major pixels.
    pub fn local(&self, pixel: usize, frame_width: usize) -> usize {
        let (x, y) = (pixel % frame_width, pixel / frame_width);
        (y - self.rows.start) * self.width() + (x - self.columns.start)
    }

    /// [`Window::local`] and the frame pixel of [`Window::position`] for
    /// a frame `frame_width` wide, for per-point use: an offset where the
    /// window spans whole rows of the frame (every tile but those of a
    /// row too wide for one), instead of a division per point (about a
    /// fifth of accumulating spots' tile).
    pub fn indexing(&self, frame_width: usize) -> PixelIndexing<'_> {
        PixelIndexing {
            window: self,
            frame_width,
            whole_rows: (self.columns == (0..frame_width)).then_some(self.rows.start * frame_width),
        }
    }
}

/// See [`Window::indexing`].
#[derive(Clone, Copy)]
pub struct PixelIndexing<'a> {
    window: &'a Window,
    frame_width: usize,
    /// The frame pixel of the window's first, where it spans whole rows.
    whole_rows: Option<usize>,
}

impl PixelIndexing<'_> {
    /// [`Window::local`].
    pub fn local(&self, pixel: usize) -> usize {
        match self.whole_rows {
            Some(first) => pixel - first,
            None => self.window.local(pixel, self.frame_width),
        }
    }

    /// The frame pixel of the window's `i`th.
    pub fn frame_pixel(&self, i: usize) -> usize {
        match self.whole_rows {
            Some(first) => first + i,
            None => {
                let (x, y) = self.window.position(i);
                y * self.frame_width + x
            }
        }
    }
}

/// The tiles of a `width` x `height` image with `samples` samples per
/// pixel, row-major: strips of as many whole rows as fit in
/// [`POINTS_PER_TILE`], a strip's row cut into columns only when one row
/// holds more than that.
pub fn tiles(width: usize, height: usize, samples: usize) -> Vec<Window> {
    tiles_in(&Window::full(width, height), samples)
}

/// [`tiles`] of the pixels of `area` (a crop window of a frame).
pub fn tiles_in(area: &Window, samples: usize) -> Vec<Window> {
    let (width, height) = (area.width(), area.height());
    let per_row = (width * samples).max(1);
    let rows = (POINTS_PER_TILE / per_row).clamp(1, height.max(1));
    let columns = (POINTS_PER_TILE / samples.max(1)).clamp(1, width.max(1));
    let mut out = Vec::new();
    for y in area.rows.clone().step_by(rows) {
        for x in area.columns.clone().step_by(columns) {
            out.push(Window {
                columns: x..(x + columns).min(area.columns.end),
                rows: y..(y + rows).min(area.rows.end),
            });
        }
    }
    out
}

/// Assembles tiles, in the order [`tiles`] gives them, into strips of
/// whole rows.
pub struct Strips {
    width: usize,
    /// The columns the strips span (a crop window's).
    columns: Range<usize>,
    strip: Image,
    first_row: usize,
}

impl Strips {
    /// Strips of an image `width` pixels wide.
    pub fn new(width: usize) -> Strips {
        Strips::spanning(0..width)
    }

    /// Strips of the columns `columns` of a frame (see [`tiles_in`]).
    pub fn spanning(columns: Range<usize>) -> Strips {
        let width = columns.len();
        Strips {
            width,
            columns,
            strip: Image {
                width,
                height: 0,
                rgba: Vec::new(),
            },
            first_row: 0,
        }
    }

    /// Adds the image of `tile`; returns the strip (its first row and its
    /// pixels) when the tile completes it.
    pub fn add(&mut self, tile: &Window, image: &Image) -> Option<(usize, Image)> {
        if tile.columns.start == self.columns.start {
            self.first_row = tile.rows.start;
            self.strip = Image {
                width: self.width,
                height: tile.height(),
                rgba: vec![[0.0; 4]; self.width * tile.height()],
            };
        }
        for (row, src) in image.rgba.chunks(tile.width().max(1)).enumerate() {
            let at = row * self.width + tile.columns.start - self.columns.start;
            self.strip.rgba[at..at + src.len()].copy_from_slice(src);
        }
        (tile.columns.end == self.columns.end).then(|| {
            let done = std::mem::replace(
                &mut self.strip,
                Image {
                    width: self.width,
                    height: 0,
                    rgba: Vec::new(),
                },
            );
            (self.first_row, done)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A window's i-th pixel is where `pixels` puts it, and `local` maps
    /// it back to i.
    #[test]
    fn positions_follow_the_windows_pixel_order() {
        let frame_width = 10;
        // Part of some rows, and whole rows (the offset path).
        for columns in [3..8, 0..10] {
            let window = Window {
                columns,
                rows: 2..6,
            };
            let indexing = window.indexing(frame_width);
            for (i, (x, y, pixel)) in window.pixels(frame_width).enumerate() {
                assert_eq!(window.position(i), (x, y));
                assert_eq!(window.local(pixel, frame_width), i);
                assert_eq!(indexing.local(pixel), i);
                assert_eq!(indexing.frame_pixel(i), pixel);
            }
        }
    }

    /// Tiles cover every pixel once, in strips of whole rows, and hold at
    /// most `POINTS_PER_TILE` points (one pixel at least).
    #[test]
    fn tiles_cover_the_image_once_within_the_point_budget() {
        for (w, h, samples) in [
            (1, 1, 1),
            (640, 480, 4),
            (8192, 8192, 16),
            (16384, 3, 256),
            (3, 16384, 256),
        ] {
            let mut seen = vec![0u8; w * h];
            let mut strip_rows: Option<Range<usize>> = None;
            for t in tiles(w, h, samples) {
                assert!(t.width() * t.height() * samples <= POINTS_PER_TILE.max(samples));
                if t.columns.start == 0 {
                    strip_rows = Some(t.rows.clone());
                }
                assert_eq!(
                    Some(&t.rows),
                    strip_rows.as_ref(),
                    "a strip shares its rows"
                );
                for (_, _, p) in t.pixels(w) {
                    seen[p] += 1;
                }
            }
            assert!(seen.iter().all(|n| *n == 1), "{w}x{h}");
        }
    }

    /// Strips reassemble the tiles' pixels where they belong.
    #[test]
    fn strips_put_tiles_in_place() {
        let (w, h) = (5, 3);
        let windows = [
            Window {
                columns: 0..2,
                rows: 0..3,
            },
            Window {
                columns: 2..5,
                rows: 0..3,
            },
        ];
        let mut strips = Strips::new(w);
        let mut done = None;
        for t in &windows {
            let image = Image {
                width: t.width(),
                height: t.height(),
                rgba: t.pixels(w).map(|(_, _, p)| [p as f32; 4]).collect(),
            };
            done = strips.add(t, &image);
            assert_eq!(done.is_some(), t.columns.end == w);
        }
        let (first, strip) = done.unwrap();
        assert_eq!(first, 0);
        assert!((0..w * h).all(|p| strip.rgba[p][0] == p as f32));
    }
}
