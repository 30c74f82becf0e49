//! A model's icon, declared as shapes in its `[icon]` table and drawn here twice: as
//! `terminalsAndIcons/icon.svg` and, rasterised, as `icon.png` (FMI 3.0, 2.4.9; the FMI 2.0 FMU
//! also as `model.png`). The shapes are in the icon's coordinates, −100 … 100 both ways with y up
//! (the default `CoordinateSystem` of `terminalsAndIcons.xml`), painted in order.

use crate::error::Error;
use serde::Deserialize;
use std::fmt::Write;

/// The PNG's width and height in pixels: one per icon unit, above the 100 × 100 that checkers
/// recommend.
const PIXELS: u32 = 200;
/// Samples per pixel along each axis, for smooth edges.
const SAMPLES: u32 = 4;

/// `[icon]`: the shapes, painted in order.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IconSpec {
    /// The shapes, back to front.
    pub shape: Vec<Shape>,
}

/// One shape: its geometry and how it is painted.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shape {
    /// `rect` (two corners), `circle` (centre; `radius`), `polygon` (closed) or `line` (open).
    pub kind: Kind,
    /// The points, `[x, y]`, in icon coordinates.
    pub points: Vec<[f64; 2]>,
    /// A circle's radius.
    pub radius: Option<f64>,
    /// Fill colour, `#rrggbb` (not for a `line`).
    pub fill: Option<String>,
    /// Outline colour, `#rrggbb`.
    pub stroke: Option<String>,
    /// Outline width in icon units (default 2).
    pub width: Option<f64>,
}

/// The geometries a [`Shape`] may have.
#[derive(Clone, Copy, Deserialize, PartialEq)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// An axis-aligned rectangle between two corners.
    Rect,
    /// A circle about one point.
    Circle,
    /// A closed polygon.
    Polygon,
    /// An open polyline, stroked only.
    Line,
}

/// A checked shape: corners and colours resolved.
struct Paint {
    kind: Kind,
    points: Vec<[f64; 2]>,
    radius: f64,
    fill: Option<[u8; 3]>,
    stroke: Option<[u8; 3]>,
    width: f64,
}

/// The icon as SVG text and as PNG bytes.
pub(crate) fn draw(icon: &IconSpec) -> Result<(String, Vec<u8>), Error> {
    let shapes = icon
        .shape
        .iter()
        .enumerate()
        .map(|(i, s)| check(s, i + 1))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((svg(&shapes), png(&raster(&shapes))?))
}

/// Shape number `shape` (from 1), checked.
fn check(s: &Shape, shape: usize) -> Result<Paint, Error> {
    let wanted = match s.kind {
        Kind::Rect => s.points.len() == 2,
        Kind::Circle => s.points.len() == 1 && s.radius.is_some_and(|r| r > 0.0),
        Kind::Polygon => s.points.len() >= 3,
        Kind::Line => s.points.len() >= 2 && s.fill.is_none(),
    };
    if !wanted {
        return Err(Error::ShapeGeometry { shape });
    }
    let colour = |text| colour(text, shape);
    let fill = s.fill.as_deref().map(colour).transpose()?;
    let stroke = s.stroke.as_deref().map(colour).transpose()?;
    if fill.is_none() && stroke.is_none() {
        return Err(Error::ShapeUnpainted { shape });
    }
    let mut points = s.points.clone();
    if s.kind == Kind::Rect {
        let [[x1, y1], [x2, y2]] = [points[0], points[1]];
        points = vec![[x1, y1], [x2, y1], [x2, y2], [x1, y2]];
    }
    Ok(Paint {
        kind: s.kind,
        points,
        radius: s.radius.unwrap_or(0.0),
        fill,
        stroke,
        width: s.width.unwrap_or(2.0),
    })
}

/// `#rrggbb` of shape number `shape`.
fn colour(text: &str, shape: usize) -> Result<[u8; 3], Error> {
    let bad = |source| Error::Colour {
        shape,
        colour: text.into(),
        source,
    };
    let hex = text
        .strip_prefix('#')
        .filter(|h| h.len() == 6 && h.is_ascii())
        .ok_or_else(|| bad(None))?;
    let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).map_err(|e| bad(Some(e)));
    Ok([byte(0)?, byte(2)?, byte(4)?])
}

fn hex([r, g, b]: [u8; 3]) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// SVG with the icon's coordinates as its user space (y flipped to point up).
fn svg(shapes: &[Paint]) -> String {
    let mut s = format!("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{PIXELS}\" height=\"{PIXELS}\" viewBox=\"-100 -100 200 200\">\n<g transform=\"scale(1,-1)\" stroke-linejoin=\"round\" stroke-linecap=\"round\">\n");
    for p in shapes {
        let fill = p.fill.map(hex).unwrap_or("none".into());
        let stroke = p.stroke.map(hex).unwrap_or("none".into());
        let paint = format!(
            "fill=\"{fill}\" stroke=\"{stroke}\" stroke-width=\"{}\"",
            p.width
        );
        let points: Vec<String> = p.points.iter().map(|[x, y]| format!("{x},{y}")).collect();
        let _ = match p.kind {
            Kind::Circle => writeln!(
                s,
                "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" {paint}/>",
                p.points[0][0], p.points[0][1], p.radius
            ),
            Kind::Line => writeln!(s, "<polyline points=\"{}\" {paint}/>", points.join(" ")),
            Kind::Rect | Kind::Polygon => {
                writeln!(s, "<polygon points=\"{}\" {paint}/>", points.join(" "))
            }
        };
    }
    s.push_str("</g>\n</svg>\n");
    s
}

/// Straight-alpha RGBA pixels, row by row from the top, each shape painted over the last.
fn raster(shapes: &[Paint]) -> Vec<u8> {
    let mut image = vec![[0.0f64; 4]; (PIXELS * PIXELS) as usize];
    for (n, px) in image.iter_mut().enumerate() {
        let (i, j) = (n as u32 % PIXELS, n as u32 / PIXELS);
        for p in shapes {
            for (cover, rgb) in [
                (fill_cover(p, i, j), p.fill),
                (stroke_cover(p, i, j), p.stroke),
            ] {
                if let (Some(rgb), true) = (rgb, cover > 0.0) {
                    over(px, rgb, cover);
                }
            }
        }
    }
    image
        .iter()
        .flat_map(|[r, g, b, a]| {
            let c = |v: f64| (v / a.max(1e-12) * 255.0).round().clamp(0.0, 255.0) as u8;
            [c(*r), c(*g), c(*b), (a * 255.0).round() as u8]
        })
        .collect()
}

/// `rgb` with coverage `alpha` over a premultiplied pixel.
fn over(px: &mut [f64; 4], rgb: [u8; 3], alpha: f64) {
    for k in 0..3 {
        px[k] = f64::from(rgb[k]) / 255.0 * alpha + px[k] * (1.0 - alpha);
    }
    px[3] = alpha + px[3] * (1.0 - alpha);
}

/// The fraction of pixel (`i`, `j`)'s samples for which `hit` holds.
fn cover(i: u32, j: u32, hit: impl Fn(f64, f64) -> bool) -> f64 {
    let step = 1.0 / f64::from(SAMPLES);
    let mut n = 0;
    for a in 0..SAMPLES {
        for b in 0..SAMPLES {
            let x = -100.0 + f64::from(i) + (f64::from(a) + 0.5) * step;
            let y = 100.0 - f64::from(j) - (f64::from(b) + 0.5) * step;
            n += u32::from(hit(x, y));
        }
    }
    f64::from(n) / f64::from(SAMPLES * SAMPLES)
}

fn fill_cover(p: &Paint, i: u32, j: u32) -> f64 {
    if p.fill.is_none() {
        return 0.0;
    }
    match p.kind {
        Kind::Circle => cover(i, j, |x, y| distance(p.points[0], [x, y]) <= p.radius),
        _ => cover(i, j, |x, y| inside(&p.points, x, y)),
    }
}

fn stroke_cover(p: &Paint, i: u32, j: u32) -> f64 {
    if p.stroke.is_none() {
        return 0.0;
    }
    let half = p.width / 2.0;
    match p.kind {
        Kind::Circle => cover(i, j, |x, y| {
            (distance(p.points[0], [x, y]) - p.radius).abs() <= half
        }),
        _ => {
            let closed = p.kind != Kind::Line;
            cover(i, j, |x, y| near_path(&p.points, closed, [x, y], half))
        }
    }
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Even-odd rule.
fn inside(points: &[[f64; 2]], x: f64, y: f64) -> bool {
    let mut inside = false;
    for (k, a) in points.iter().enumerate() {
        let b = points[(k + 1) % points.len()];
        if (a[1] > y) != (b[1] > y) && x < a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]) {
            inside = !inside;
        }
    }
    inside
}

fn near_path(points: &[[f64; 2]], closed: bool, q: [f64; 2], half: f64) -> bool {
    let segments = if closed {
        points.len()
    } else {
        points.len() - 1
    };
    (0..segments).any(|k| segment_distance(points[k], points[(k + 1) % points.len()], q) <= half)
}

fn segment_distance(a: [f64; 2], b: [f64; 2], q: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let t = if len2 == 0.0 {
        0.0
    } else {
        (((q[0] - a[0]) * d[0] + (q[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0)
    };
    distance([a[0] + t * d[0], a[1] + t * d[1]], q)
}

fn png(rgba: &[u8]) -> Result<Vec<u8>, Error> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, PIXELS, PIXELS);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(Error::Png)?;
    writer.write_image_data(rgba).map_err(Error::Png)?;
    writer.finish().map_err(Error::Png)?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shape(kind: Kind, points: Vec<[f64; 2]>, fill: Option<&str>) -> Shape {
        Shape {
            kind,
            points,
            radius: (kind == Kind::Circle).then_some(20.0),
            fill: fill.map(String::from),
            stroke: Some("#000000".into()),
            width: Some(4.0),
        }
    }

    fn pixel(rgba: &[u8], x: f64, y: f64) -> [u8; 4] {
        let (i, j) = ((x + 100.0) as usize, (100.0 - y) as usize);
        let n = 4 * (j * PIXELS as usize + i);
        [rgba[n], rgba[n + 1], rgba[n + 2], rgba[n + 3]]
    }

    #[test]
    fn shapes_are_painted_where_declared_and_in_order() {
        let rect = shape(
            Kind::Rect,
            vec![[-50.0, -50.0], [50.0, 50.0]],
            Some("#ff0000"),
        );
        let circle = shape(Kind::Circle, vec![[0.0, 0.0]], Some("#0000ff"));
        let shapes = [check(&rect, 1).unwrap(), check(&circle, 2).unwrap()];
        let rgba = raster(&shapes);
        assert_eq!(
            pixel(&rgba, 0.5, 0.5),
            [0, 0, 255, 255],
            "the circle over the rect"
        );
        assert_eq!(pixel(&rgba, 40.5, -40.5), [255, 0, 0, 255], "the rect");
        assert_eq!(
            pixel(&rgba, 50.0, 0.5),
            [0, 0, 0, 255],
            "the rect's outline"
        );
        assert_eq!(pixel(&rgba, 80.5, 80.5)[3], 0, "outside: transparent");
        assert_eq!(
            pixel(&rgba, 0.5, 20.0),
            [0, 0, 0, 255],
            "the circle's outline"
        );
    }

    #[test]
    fn the_png_is_200_pixels_square_and_the_svg_names_every_shape() {
        let icon = IconSpec {
            shape: vec![
                shape(
                    Kind::Polygon,
                    vec![[0.0, 0.0], [50.0, 0.0], [0.0, 50.0]],
                    Some("#00ff00"),
                ),
                shape(Kind::Line, vec![[-90.0, -90.0], [90.0, 90.0]], None),
            ],
        };
        let (svg, png) = draw(&icon).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        assert_eq!(
            &png[16..24],
            [0, 0, 0, 200, 0, 0, 0, 200],
            "IHDR width, height"
        );
        assert!(
            svg.contains("<polygon points=\"0,0 50,0 0,50\" fill=\"#00ff00\""),
            "{svg}"
        );
        assert!(
            svg.contains("<polyline points=\"-90,-90 90,90\" fill=\"none\""),
            "{svg}"
        );
    }

    #[test]
    fn a_malformed_shape_is_refused_with_its_number() {
        let bad = |s: Shape| draw(&IconSpec { shape: vec![s] }).unwrap_err().to_string();
        let e = bad(shape(Kind::Rect, vec![[0.0, 0.0]], None));
        assert!(e.starts_with("icon shape 1: a rect has 2 points"), "{e}");
        let e = bad(shape(
            Kind::Line,
            vec![[0.0, 0.0], [1.0, 1.0]],
            Some("#ffffff"),
        ));
        assert!(e.contains("no fill"), "{e}");
        let e = bad(shape(Kind::Circle, vec![[0.0, 0.0]], Some("red")));
        assert!(e.contains("colour \"red\" is not #rrggbb"), "{e}");
    }
}
