//! `salt gallery PATH... -o DIR`: a shader library at a glance. Every
//! shader found (files and folders, recursively) is compiled and rendered
//! as `salt render X.sl` renders it (a surface on the default scene, the
//! other types in their preview scenes) into a thumbnail; `DIR/index.html`
//! shows them in a grid with each shader's name, type, parameters, render
//! time and diagnostics (a failed one with its first error), sortable and
//! filterable in the page. The page is one file with its style and script
//! inline: it loads nothing from the network.

use super::check::{find, Kind};
use crate::args::{OutputPlace, PartnerArgs, RenderArgs, ShadeArgs, SourceArgs};
use crate::common::{options, read};
use crate::report::{self, say};
use salt_compiler::diag::Severity;
use salt_runtime::backend::Choice;
use salt_runtime::info::ShaderInfo;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One card of the page.
struct Card {
    source: PathBuf,
    name: String,
    kind: String,
    params: Vec<String>,
    /// The thumbnail's file name in the gallery folder.
    image: Option<String>,
    render_ms: Option<f64>,
    /// Every diagnostic, as `salt check` prints it.
    diagnostics: String,
    /// The first error, where the shader failed.
    error: Option<String>,
}

pub(crate) fn run(
    paths: &[PathBuf],
    out: &Path,
    size: &str,
    backend: Choice,
    src: &SourceArgs,
) -> Result<(), String> {
    if paths.is_empty() {
        return Err("error: `salt gallery` needs at least one shader file or folder".into());
    }
    crate::args::parse_size(size)?;
    let found = find(paths)?;
    if let Some(p) = found.missing.first() {
        return Err(format!(
            "error: cannot read `{}`: no such file or folder",
            p.display()
        ));
    }
    let shaders: Vec<&PathBuf> = found
        .files
        .iter()
        .filter(|(_, k)| *k == Kind::Shader)
        .map(|(p, _)| p)
        .collect();
    if shaders.is_empty() {
        return Err("error: no shaders (.sl) to show".into());
    }
    std::fs::create_dir_all(out)
        .map_err(|e| format!("error: cannot create `{}`: {e}", out.display()))?;
    let bar = report::progress(shaders.len() as u64, "gallery", "shaders");
    let mut cards = Vec::new();
    for (i, path) in shaders.iter().enumerate() {
        cards.push(card(i, path, out, size, backend, src));
        bar.inc(1);
    }
    drop(bar);
    let page = out.join("index.html");
    std::fs::write(&page, html(&cards))
        .map_err(|e| format!("error: cannot write `{}`: {e}", page.display()))?;
    let failed = cards.iter().filter(|c| c.error.is_some()).count();
    say!(
        "wrote {} ({} shaders, {failed} failed)",
        page.display(),
        cards.len()
    );
    Ok(())
}

/// Compiles and renders one shader (its notes muted: the page has them).
fn card(
    index: usize,
    path: &Path,
    out: &Path,
    size: &str,
    backend: Choice,
    src: &SourceArgs,
) -> Card {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut card = Card {
        source: path.to_path_buf(),
        name: stem.clone(),
        kind: String::new(),
        params: Vec::new(),
        image: None,
        render_ms: None,
        diagnostics: String::new(),
        error: None,
    };
    let compiled = read(path).and_then(|text| {
        let opts = options(src, &[])?;
        Ok(salt_compiler::compile_source(
            &path.display().to_string(),
            &text,
            &opts,
        ))
    });
    let c = match compiled {
        Ok(c) => c,
        Err(e) => {
            card.error = Some(e);
            return card;
        }
    };
    card.diagnostics = c.render_diagnostics();
    if let Some(sh) = c.shader.as_ref().filter(|_| c.ok()) {
        let info = ShaderInfo::of(sh).to_json();
        card.name = sh.name.clone();
        card.kind = sh.kind.name().to_string();
        card.params = info["parameters"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|p| {
                let default = match &p["default"] {
                    serde_json::Value::Null => String::new(),
                    d => format!(" = {d}"),
                };
                format!(
                    "{} {}{default}",
                    p["type"].as_str().unwrap_or(""),
                    p["name"].as_str().unwrap_or("")
                )
            })
            .collect();
    } else {
        card.error = c
            .diagnostics
            .list
            .iter()
            .find(|d| d.severity == Severity::Error)
            .map(|d| format!("{}: {}", c.sources.location(d.span), d.message));
        return card;
    }
    let image = format!("{index:03}-{stem}.png");
    let args = RenderArgs {
        output: Some(out.join(&image)),
        size: Some(size.to_string()),
        backend,
        samples: None,
        frame: None,
        place: OutputPlace::default(),
        partners: PartnerArgs::default(),
        shade: ShadeArgs {
            params: Vec::new(),
            scene: None,
            src: src.clone(),
        },
    };
    let start = Instant::now();
    match report::muted(|| super::render::run(path, &args)) {
        Ok(()) => {
            card.image = Some(image);
            card.render_ms = Some(start.elapsed().as_secs_f64() * 1e3);
        }
        Err(e) => card.error = Some(e),
    }
    card
}

/// Text made safe for HTML.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// The page: the cards as static HTML (readable without the script),
/// and a script that sorts and filters them.
fn html(cards: &[Card]) -> String {
    let mut body = String::new();
    for c in cards {
        let failed = c.error.is_some();
        let _ = writeln!(
            body,
            "<figure class=\"shader{}\" data-name=\"{}\" data-type=\"{}\" data-ms=\"{}\">",
            if failed { " failed" } else { "" },
            escape(&c.name),
            escape(&c.kind),
            c.render_ms.map_or(-1.0, |m| m),
        );
        match &c.image {
            Some(img) => {
                let _ = writeln!(
                    body,
                    "<img src=\"{}\" alt=\"{}\">",
                    escape(img),
                    escape(&c.name)
                );
            }
            None => body.push_str("<div class=\"missing\">no picture</div>\n"),
        }
        let _ = writeln!(
            body,
            "<figcaption><b class=\"name\">{}</b> <span class=\"type\">{}</span>",
            escape(&c.name),
            escape(if c.kind.is_empty() { "?" } else { &c.kind })
        );
        let _ = writeln!(
            body,
            "<div class=\"file\">{}</div>",
            escape(&c.source.display().to_string())
        );
        if let Some(ms) = c.render_ms {
            let _ = writeln!(body, "<div class=\"time\">rendered in {ms:.0} ms</div>");
        }
        if !c.params.is_empty() {
            body.push_str("<ul class=\"params\">");
            for p in &c.params {
                let _ = write!(body, "<li>{}</li>", escape(p));
            }
            body.push_str("</ul>\n");
        }
        if let Some(e) = &c.error {
            let _ = writeln!(body, "<pre class=\"error\">{}</pre>", escape(e));
        }
        if !c.diagnostics.is_empty() {
            let _ = writeln!(
                body,
                "<details><summary>diagnostics</summary><pre>{}</pre></details>",
                escape(&c.diagnostics)
            );
        }
        body.push_str("</figcaption></figure>\n");
    }
    let failed = cards.iter().filter(|c| c.error.is_some()).count();
    format!(
        r#"<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>Salt gallery</title>
<style>
body {{ font: 14px system-ui, sans-serif; margin: 1em; background: #f4f4f2; color: #222; }}
header {{ display: flex; gap: 1em; align-items: center; flex-wrap: wrap; margin-bottom: 1em; }}
#grid {{ display: grid; grid-template-columns: repeat(auto-fill, minmax(220px, 1fr)); gap: 12px; }}
figure {{ margin: 0; background: #fff; border-radius: 6px; padding: 8px; box-shadow: 0 1px 2px #0002; }}
figure.failed {{ outline: 2px solid #c33; }}
figure img, .missing {{ width: 100%; aspect-ratio: 1; object-fit: contain; background: #000; display: block; }}
.missing {{ color: #aaa; display: flex; align-items: center; justify-content: center; }}
.type {{ color: #666; }}
.file, .time {{ color: #888; font-size: 12px; }}
.params {{ margin: 4px 0; padding-left: 1.2em; font: 12px ui-monospace, monospace; }}
pre {{ white-space: pre-wrap; font: 12px ui-monospace, monospace; }}
pre.error {{ color: #a00; }}
</style>
</head>
<body>
<header>
<b>{count} shaders, {failed} failed</b>
<label>filter <input id="filter" type="search" placeholder="name, type or parameter"></label>
<label>type <select id="type"><option value="">all</option><option>surface</option><option>displacement</option><option>light</option><option>volume</option><option>imager</option></select></label>
<label>sort <select id="sort"><option value="name">name</option><option value="type">type</option><option value="ms">render time</option><option value="failed">failed first</option></select></label>
</header>
<main id="grid">
{body}</main>
<script>
"use strict";
const grid = document.getElementById("grid");
const cards = Array.from(grid.querySelectorAll("figure.shader"));
function update() {{
  const text = document.getElementById("filter").value.toLowerCase();
  const type = document.getElementById("type").value;
  const sort = document.getElementById("sort").value;
  for (const c of cards) {{
    const shown = c.textContent.toLowerCase().includes(text) && (!type || c.dataset.type === type);
    c.hidden = !shown;
  }}
  const key = {{
    name: (c) => c.dataset.name,
    type: (c) => c.dataset.type + " " + c.dataset.name,
    ms: (c) => Number(c.dataset.ms),
    failed: (c) => (c.classList.contains("failed") ? 0 : 1),
  }}[sort];
  const sorted = cards.slice().sort((a, b) => {{
    const x = key(a), y = key(b);
    return x < y ? -1 : x > y ? 1 : 0;
  }});
  for (const c of sorted) grid.appendChild(c);
}}
for (const id of ["filter", "type", "sort"]) document.getElementById(id).addEventListener("input", update);
update();
</script>
</body>
</html>
"#,
        count = cards.len(),
    )
}
