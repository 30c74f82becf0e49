//! `documentation/index.html`: the model's version, authors and licence, and every variable with
//! its unit, default, range and meaning.

use crate::declaration::CAUSALITIES;
use crate::declaration::{Spec, Var};
use crate::{fmt_real, Package};
use std::fmt::Write;

pub(crate) fn html(spec: &Spec, package: &Package, vars: &[Var], guid: &str) -> String {
    let mut h = String::new();
    let _ = writeln!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{0}</title>\n<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #bbb;padding:2px 6px;vertical-align:top}}</style></head><body>\n<h1>{0}</h1>\n<p>{1}</p>\n<p>FMI 2.0 co-simulation, GUID <code>{guid}</code>; as FMI 3.0 co-simulation (where packaged so) the same variables, this GUID the instantiationToken, each <code>name[i]</code> below an element of the array <code>name</code>. All quantities SI; pressures absolute.</p>",
        spec.model_name,
        escape(&spec.description)
    );
    let _ = writeln!(
        h,
        "<p>Version {}, by {}. {}. Licence: {}.</p>",
        escape(&package.version),
        escape(&package.author()),
        escape(&package.copyright()),
        escape(&package.license)
    );
    for causality in CAUSALITIES {
        let group: Vec<&Var> = vars.iter().filter(|v| v.causality == causality).collect();
        if group.is_empty() {
            continue;
        }
        let _ = writeln!(h, "<h2>{causality}</h2>\n<table><tr><th>name</th><th>type</th><th>unit</th><th>default</th><th>range</th><th>meaning</th><th>source of the default</th></tr>");
        for v in group {
            let start = v.start.map(|s| display_start(v, s)).unwrap_or_default();
            let range = match (v.min, v.max) {
                (None, None) => String::new(),
                (a, b) => format!(
                    "{} … {}",
                    a.map(fmt_real).unwrap_or_default(),
                    b.map(fmt_real).unwrap_or_default()
                ),
            };
            let _ = writeln!(
                h,
                "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{start}</td><td>{range}</td><td>{}</td><td>{}</td></tr>",
                escape(&v.name),
                v.ty,
                escape(v.unit.as_deref().unwrap_or("")),
                escape(&v.description),
                escape(v.source.as_deref().unwrap_or(""))
            );
        }
        h.push_str("</table>\n");
    }
    h.push_str("</body></html>\n");
    h
}

fn display_start(v: &Var, s: f64) -> String {
    match v.ty.as_str() {
        "Enumeration" => v
            .items
            .get(s as usize - 1)
            .map(|i| i[0].clone())
            .unwrap_or_default(),
        "Boolean" => (s != 0.0).to_string(),
        "Integer" => format!("{}", s as i64),
        _ => fmt_real(s),
    }
}

/// `s` with the characters HTML and XML give a meaning escaped, for text and attribute values.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
