//! A system file's diagram as an SVG picture, drawn from what the file itself says: each
//! component's box (`ssd:ElementGeometry`) with its FMU's icon (`terminalsAndIcons/icon.svg`)
//! and name, its connected connectors where `ssd:ConnectorGeometry` puts them, and each
//! connection as orthogonal lines. Nothing of the packaging's own layout is used, so the picture
//! shows the shipped geometry and cannot drift from it.

use crate::error::Error;
use fmi_package::archive::{read_member, read_text};
use roxmltree::{Document, Node};
use std::fmt::Write;
use std::io::Cursor;
use std::path::Path;

/// Pixels per unit of the system's coordinates.
const SCALE: f64 = 20.0;
/// Room around the boxes, in system units: for the connections that loop back over them.
const MARGIN: f64 = 8.0;

struct Element {
    name: String,
    /// x1, y1, x2, y2 (lower left, upper right; y up).
    bounds: [f64; 4],
    icon: Option<String>,
    /// (name, x, y) in system units.
    connectors: Vec<(String, f64, f64)>,
}

impl Element {
    fn connector(&self, name: &str) -> Option<(f64, f64)> {
        let c = self.connectors.iter().find(|c| c.0 == name)?;
        Some((c.1, c.2))
    }
}

/// The SVG of the system file at `path`.
pub fn svg(path: &Path) -> Result<String, Error> {
    const SSD: &str = "SystemStructure.ssd";
    let bytes = std::fs::read(path).map_err(|source| fmi_package::Error::Read {
        path: path.into(),
        source,
    })?;
    let text = read_text(Cursor::new(&bytes), path, SSD)?;
    let doc = Document::parse(&text).map_err(|source| fmi_package::Error::Xml {
        what: format!("{}: {SSD}", path.display()),
        source,
    })?;
    let elements = doc
        .descendants()
        .filter(|n| n.has_tag_name("Component"))
        .map(|n| element(path, &bytes, n))
        .collect::<Result<Vec<_>, _>>()?;
    let connections: Vec<[Option<&str>; 4]> = doc
        .descendants()
        .filter(|n| n.has_tag_name("Connection"))
        .map(|n| {
            [
                "startElement",
                "startConnector",
                "endElement",
                "endConnector",
            ]
            .map(|a| n.attribute(a))
        })
        .collect();
    let name = doc.root_element().attribute("name").unwrap_or("system");
    Ok(draw(name, &elements, &connections))
}

/// The component `n` of the system file `path`, whose bytes are `ssp`.
fn element(path: &Path, ssp: &[u8], n: Node) -> Result<Element, Error> {
    let name = n.attribute("name").unwrap_or_default().to_string();
    let geometry = n
        .children()
        .find(|c| c.has_tag_name("ElementGeometry"))
        .ok_or_else(|| Error::NoElementGeometry {
            element: name.clone(),
        })?;
    let coordinate = |attribute: &'static str| {
        geometry
            .attribute(attribute)
            .and_then(|v| v.parse::<f64>().ok())
            .ok_or_else(|| Error::ElementGeometry {
                element: name.clone(),
                attribute,
            })
    };
    let bounds = [
        coordinate("x1")?,
        coordinate("y1")?,
        coordinate("x2")?,
        coordinate("y2")?,
    ];
    let [x1, y1, x2, y2] = bounds;
    let connectors = n
        .descendants()
        .filter(|c| c.has_tag_name("Connector"))
        .filter_map(|c| {
            let g = c.children().find(|g| g.has_tag_name("ConnectorGeometry"))?;
            let at = |a: &str| g.attribute(a)?.parse::<f64>().ok();
            let (x, y) = (at("x")?, at("y")?);
            Some((
                c.attribute("name")?.to_string(),
                x1 + x * (x2 - x1),
                y1 + y * (y2 - y1),
            ))
        })
        .collect();
    // An FMU without an icon is drawn without one.
    let icon = n.attribute("source").and_then(|s| {
        let fmu = read_member(Cursor::new(ssp), path, s).ok()?;
        read_text(
            Cursor::new(fmu),
            &path.join(s),
            "terminalsAndIcons/icon.svg",
        )
        .ok()
    });
    Ok(Element {
        name,
        bounds,
        icon,
        connectors,
    })
}

/// The picture: boxes, icons, names, the connected connectors and the connections.
fn draw(name: &str, elements: &[Element], connections: &[[Option<&str>; 4]]) -> String {
    let extent = |corner: usize, pick: fn(f64, f64) -> f64| {
        let values = elements.iter().map(|e| e.bounds[corner]);
        values.reduce(pick).unwrap_or(0.0)
    };
    let (x_min, y_min) = (extent(0, f64::min) - MARGIN, extent(1, f64::min) - 2.0);
    let (x_max, y_max) = (extent(2, f64::max) + MARGIN, extent(3, f64::max) + MARGIN);
    let px = |x: f64| (x - x_min) * SCALE;
    let py = |y: f64| (y_max - y) * SCALE;
    let (w, h) = (px(x_max), py(y_min));
    let mut s = String::new();
    let _ = writeln!(s, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\">");
    let _ = writeln!(
        s,
        "<title>{name}</title>\n<rect width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>"
    );
    let find = |n: Option<&str>| elements.iter().find(|e| Some(e.name.as_str()) == n);
    let mut used: Vec<(&str, &str)> = Vec::new();
    let mut lanes = [0, 0];
    for [se, sc, ee, ec] in connections {
        let (Some(end), Some(ec), Some(sc)) = (find(*ee), ec, sc) else {
            continue;
        };
        let Some(to) = end.connector(ec) else {
            continue;
        };
        used.push((&end.name, ec));
        let from = match find(*se).and_then(|e| e.connector(sc).map(|p| (e, p))) {
            Some((start, p)) => {
                used.push((&start.name, sc));
                p
            }
            // A system input: drawn from the left margin.
            None => {
                let _ = writeln!(
                    s,
                    "<text x=\"{}\" y=\"{}\" font-size=\"12\">{sc}</text>",
                    px(x_min + 0.5),
                    py(to.1) - 4.0
                );
                (x_min + 0.5, to.1)
            }
        };
        let points = route(from, to, &mut lanes, y_max - MARGIN);
        let list: Vec<String> = points
            .iter()
            .map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(y)))
            .collect();
        let _ = writeln!(
            s,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"#1f6fbf\" stroke-width=\"1.5\"/>",
            list.join(" ")
        );
    }
    for e in elements {
        element_svg(&mut s, e, &used, &px, &py);
    }
    s.push_str("</svg>\n");
    s
}

/// Orthogonal lines from an output to an input: across the gap between boxes when the input lies
/// to the right, else out to the right, over the boxes and down to the input. Each line has a
/// lane of its own (`forward` or `back`: how many of its kind came before), later lines of a kind
/// further out, so that lines between connectors in the same order do not cross.
fn route(from: (f64, f64), to: (f64, f64), lanes: &mut [usize; 2], top: f64) -> Vec<(f64, f64)> {
    let forward = to.0 > from.0;
    let lane = &mut lanes[usize::from(!forward)];
    let offset = 0.4 * *lane as f64;
    *lane += 1;
    if forward {
        let mid = (from.0 + to.0) / 2.0 + offset - 2.0;
        return vec![from, (mid, from.1), (mid, to.1), to];
    }
    let y = top + 1.0 + offset;
    let (right, left) = (from.0 + 1.0 + offset, to.0 - 1.0 - offset);
    vec![
        from,
        (right, from.1),
        (right, y),
        (left, y),
        (left, to.1),
        to,
    ]
}

fn element_svg(
    s: &mut String,
    e: &Element,
    used: &[(&str, &str)],
    px: &dyn Fn(f64) -> f64,
    py: &dyn Fn(f64) -> f64,
) {
    let [x1, y1, x2, y2] = e.bounds;
    let (left, top, width, height) = (px(x1), py(y2), px(x2) - px(x1), py(y1) - py(y2));
    let _ = writeln!(s, "<rect x=\"{left}\" y=\"{top}\" width=\"{width}\" height=\"{height}\" fill=\"#f4f7fa\" stroke=\"#1f2f3f\" stroke-width=\"2\"/>");
    if let Some(icon) = &e.icon {
        let inner = icon
            .split_once('>')
            .map(|(_, rest)| rest)
            .unwrap_or_default();
        let inner = inner
            .rsplit_once("</svg>")
            .map(|(body, _)| body)
            .unwrap_or_default();
        let side = width.min(height) * 0.5;
        let _ = writeln!(s, "<svg x=\"{}\" y=\"{}\" width=\"{side}\" height=\"{side}\" viewBox=\"-100 -100 200 200\">{inner}</svg>", left + (width - side) / 2.0, top + (height - side) / 2.0);
    }
    let _ = writeln!(s, "<text x=\"{}\" y=\"{}\" font-size=\"18\" font-weight=\"bold\" text-anchor=\"middle\">{}</text>", left + width / 2.0, top - 8.0, e.name);
    for (name, x, y) in &e.connectors {
        if !used.contains(&(e.name.as_str(), name.as_str())) {
            continue;
        }
        let on_left = *x <= x1;
        let (anchor, dx) = if on_left {
            ("start", 6.0)
        } else {
            ("end", -6.0)
        };
        let _ = writeln!(
            s,
            "<circle cx=\"{}\" cy=\"{}\" r=\"3\" fill=\"#1f2f3f\"/>",
            px(*x),
            py(*y)
        );
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" font-size=\"11\" text-anchor=\"{anchor}\">{name}</text>",
            px(*x) + dx,
            py(*y) + 4.0
        );
    }
}
