//! ROS map_server maps: a YAML file and its PGM or PNG image.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::{Error, Result};
use crate::math::Vec2;
use crate::world::file::MAX_LENGTH;

use super::{GridMap, bad, check_cells, read, stem};

#[derive(Deserialize)]
struct RosYaml {
    image: String,
    resolution: f64,
    origin: Vec<f64>,
    #[serde(default)]
    negate: i64,
    occupied_thresh: f64,
    free_thresh: f64,
    #[serde(default)]
    mode: Option<String>,
}

/// The image a map's YAML names, or where only a gzipped copy of it lies beside it (maps are
/// often shipped as `map.pgm.gz`), that copy.
pub(crate) fn image_file(named: &Path) -> PathBuf {
    if named.exists() {
        return named.to_path_buf();
    }
    let mut gz = named.as_os_str().to_owned();
    gz.push(".gz");
    let gz = PathBuf::from(gz);
    if gz.exists() { gz } else { named.to_path_buf() }
}

/// Most bytes a map image may hold (or decompress to): 8 per cell at the cell limit, plus
/// a header.
const MAX_IMAGE_BYTES: u64 = crate::world::file::MAX_CELLS * 8 + (1 << 20);

/// The image's bytes, read once; a `.gz` file decompressed (bounded by
/// [`MAX_IMAGE_BYTES`], so a small file cannot unpack to gigabytes).
fn read_image_bytes(path: &Path) -> std::result::Result<Vec<u8>, String> {
    use std::io::Read;
    let f = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let gz = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gz"));
    let mut src: Box<dyn Read> = if gz {
        Box::new(flate2::read::GzDecoder::new(std::io::BufReader::new(f)))
    } else {
        Box::new(f)
    };
    let mut bytes = Vec::new();
    (&mut src)
        .take(MAX_IMAGE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| {
            if gz {
                format!("gzip: {e}")
            } else {
                e.to_string()
            }
        })?;
    if bytes.len() as u64 > MAX_IMAGE_BYTES {
        return Err(format!(
            "it holds over {} MB, more than a map of {} cells needs",
            MAX_IMAGE_BYTES >> 20,
            crate::world::file::MAX_CELLS
        ));
    }
    Ok(bytes)
}

/// A ROS map_server map: YAML (`image`, `resolution`, `origin`, `negate`,
/// `occupied_thresh`, `free_thresh`, `mode`) plus a PGM or PNG, read as map_server reads it:
/// p = (255 - v) / 255 (v / 255 with `negate`), v the mean of the colour channels; p >
/// occupied_thresh is occupied, p < free_thresh is free, anything between is unknown (and in
/// `trinary` and `scale` modes a fully transparent pixel is unknown). `raw` mode takes v
/// itself: 100 occupied, 0 free. Unknown cells are treated as obstacles, as Nav2's planners
/// do unless told to allow unknown space. The world is in the map frame: its lower-left
/// corner is at `origin` (x, y; a yaw other than 0 is refused, since a rotated map frame
/// cannot be an axis-aligned world).
pub fn read_ros(file: &Path) -> Result<GridMap> {
    let y = read_yaml(file)?;
    let mode = y.mode.as_deref().unwrap_or("trinary");
    let img_path = image_file(&file.parent().unwrap_or(Path::new(".")).join(&y.image));
    let img = read_image(&img_path)?;
    let (w, h) = (img.width() as usize, img.height() as usize);
    let occupied = occupancy(&img, &y, mode);
    Ok(GridMap {
        resolution: y.resolution as f64,
        origin: Vec2::new(y.origin[0] as f64, y.origin[1] as f64),
        // map_server's resolution is metres per pixel.
        units: Some("m".into()),
        ..GridMap::new(stem(file), w, h, occupied)
    })
}

/// The map's YAML, parsed and checked: a resolution and an origin a world can have, a yaw
/// of 0, thresholds in [0, 1] in order, and a mode map_server knows. Every error names
/// the YAML file (the image's come later and name the image).
fn read_yaml(file: &Path) -> Result<RosYaml> {
    let text = read(file)?;
    let y: RosYaml = serde_yaml_ng::from_str(&text).map_err(|e| {
        bad(
            file,
            e.location().map(|l| l.line()),
            format!("not a map_server YAML: {e}"),
        )
    })?;
    if !(y.resolution >= 1e-6 && y.resolution <= MAX_LENGTH) {
        return Err(bad(
            file,
            None,
            format!(
                "resolution: must be between 1e-6 and {MAX_LENGTH:e} (metres a pixel), got {}",
                y.resolution
            ),
        ));
    }
    check_origin(file, &y.origin)?;
    check_thresholds(file, &y)?;
    if !y.origin.iter().all(|v| v.is_finite()) {
        return Err(bad(
            file,
            None,
            "origin: x, y and yaw must be finite numbers",
        ));
    }
    let mode = y.mode.as_deref().unwrap_or("trinary");
    if !matches!(mode, "trinary" | "scale" | "raw") {
        return Err(bad(
            file,
            None,
            format!("mode: unknown mode {mode:?} (trinary, scale or raw)"),
        ));
    }
    Ok(y)
}

/// `origin` is [x, y, yaw], the yaw 0 (a rotated map frame cannot be an axis-aligned
/// world), x and y within the largest length a world may have.
fn check_origin(file: &Path, origin: &[f64]) -> Result<()> {
    if origin.len() != 3 {
        return Err(bad(file, None, "origin: expected [x, y, yaw]"));
    }
    if origin[2].abs() > 1e-9 {
        return Err(bad(
            file,
            None,
            format!("origin: a yaw of {} is not supported (0 only)", origin[2]),
        ));
    }
    if !(origin[0].abs() <= MAX_LENGTH && origin[1].abs() <= MAX_LENGTH) {
        return Err(bad(
            file,
            None,
            format!("origin: x and y must be finite and within +-{MAX_LENGTH:e}"),
        ));
    }
    Ok(())
}

/// Both thresholds in [0, 1], the free one not above the occupied one.
fn check_thresholds(file: &Path, y: &RosYaml) -> Result<()> {
    for (key, v) in [
        ("occupied_thresh", y.occupied_thresh),
        ("free_thresh", y.free_thresh),
    ] {
        if !(0.0..=1.0).contains(&v) {
            return Err(bad(
                file,
                None,
                format!("{key}: must be a number in [0, 1], got {v}"),
            ));
        }
    }
    if y.free_thresh > y.occupied_thresh {
        return Err(bad(
            file,
            None,
            format!(
                "free_thresh {} is above occupied_thresh {}",
                y.free_thresh, y.occupied_thresh
            ),
        ));
    }
    Ok(())
}

/// The map image at `img_path` (gzipped or not), decoded only once its header's size has
/// passed the cell limit: a small file that claims a huge image costs nothing.
fn read_image(img_path: &Path) -> Result<image::DynamicImage> {
    let img_err = |e: &dyn std::fmt::Display| Error::Input {
        file: Some(img_path.to_path_buf()),
        location: None,
        what: format!("cannot read the map image: {e}"),
    };
    let bytes = read_image_bytes(img_path).map_err(|e| img_err(&e))?;
    let reader = || {
        image::ImageReader::new(std::io::Cursor::new(&bytes[..]))
            .with_guessed_format()
            .map_err(|e| img_err(&e))
    };
    // Its size from the header, checked before the pixels are decoded.
    let (iw, ih) = reader()?.into_dimensions().map_err(|e| img_err(&e))?;
    if iw == 0 || ih == 0 {
        return Err(img_err(&format!("the image is {iw} x {ih} pixels: empty")));
    }
    check_cells(img_path, iw as usize, ih as usize)?;
    reader()?.decode().map_err(|e| img_err(&e))
}

/// Which cells of `img` are obstacles (occupied or unknown) under `y`'s thresholds and
/// `mode`, row 0 at the bottom (the image's last row: the map frame's y points up).
fn occupancy(img: &image::DynamicImage, y: &RosYaml, mode: &str) -> Vec<bool> {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let has_alpha = img.color().has_alpha();
    // map_server's reading of one pixel: its grey value `v` (the mean of r, g, b for a
    // colour image) and whether it is transparent.
    let occupied_at = |v: f64, transparent: bool| -> bool {
        if mode == "raw" {
            v >= 100.0 || (v > 0.0 && v < 100.0 && v / 100.0 > y.free_thresh)
        } else {
            let p = if y.negate != 0 {
                v / 255.0
            } else {
                (255.0 - v) / 255.0
            };
            let unknown = transparent || (p <= y.occupied_thresh && p >= y.free_thresh);
            p > y.occupied_thresh || unknown
        }
    };
    let mut occupied = vec![false; w * h];
    if let Some(grey) = img.as_luma8() {
        // An 8-bit grey image (every PGM map): one table of the 256 values, no conversion
        // (converting 4 million pixels to RGBA took a tenth of a 2000 x 2000 map's plan).
        let table: Vec<bool> = (0..=255u8).map(|v| occupied_at(v as f64, false)).collect();
        for (yy, row) in grey.as_raw().chunks_exact(w).enumerate() {
            let out = &mut occupied[(h - 1 - yy) * w..(h - yy) * w];
            for (o, &v) in out.iter_mut().zip(row) {
                *o = table[v as usize];
            }
        }
    } else {
        let rgba = img.to_rgba8();
        for (x, yy, px) in rgba.enumerate_pixels() {
            let [r, g, b, a] = px.0;
            let v = if img.color().has_color() {
                (r as f64 + g as f64 + b as f64) / 3.0
            } else {
                r as f64
            };
            occupied[(h - 1 - yy as usize) * w + x as usize] = occupied_at(v, has_alpha && a == 0);
        }
    }
    occupied
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The same map as an 8-bit grey PGM (the table of grey values) and as an RGB PNG
    /// (the general path through RGBA): the same cells occupied, in every mode and with
    /// `negate`, over all 256 grey values and both thresholds' edges.
    #[test]
    fn grey_and_colour_images_read_alike() {
        let dir = std::env::temp_dir().join(format!("antnav-ros-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (w, h) = (32u32, 8u32);
        let grey = image::GrayImage::from_fn(w, h, |x, y| image::Luma([(y * w + x) as u8]));
        let rgb = image::RgbImage::from_fn(w, h, |x, y| {
            let v = (y * w + x) as u8;
            image::Rgb([v, v, v])
        });
        grey.save(dir.join("m.pgm")).unwrap();
        rgb.save(dir.join("m.png")).unwrap();
        for (mode, negate) in [("trinary", 0), ("trinary", 1), ("scale", 0), ("raw", 0)] {
            let mut maps = Vec::new();
            for img in ["m.pgm", "m.png"] {
                let yaml = dir.join(format!("{img}.yaml"));
                std::fs::write(
                    &yaml,
                    format!(
                        "image: {img}\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\n\
                         negate: {negate}\noccupied_thresh: 0.65\nfree_thresh: 0.196\n\
                         mode: {mode}\n"
                    ),
                )
                .unwrap();
                maps.push(read_ros(&yaml).unwrap());
            }
            assert_eq!(maps[0].occupied, maps[1].occupied, "{mode} negate {negate}");
            let n = maps[0].occupied.iter().filter(|&&o| o).count();
            assert!(n > 0 && n < (w * h) as usize, "{mode}: {n} occupied of 256");
            // Row 0 of the image (values 0-31, black) is the map's top row.
            let top = &maps[0].occupied[((h - 1) * w) as usize..];
            assert_eq!(
                top[0],
                mode != "raw" && negate == 0,
                "{mode} negate {negate}"
            );
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}
