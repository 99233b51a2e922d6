//! `index.html`: the capture as one self-contained page, made from the manifest. No network
//! and no fetch (browsers refuse file:// fetches): the page is static HTML that names the
//! images by their relative paths, with a little script to enlarge an image on click and to
//! mark each image as loaded (`data-loaded="yes"`), which the headless-browser test reads.

use serde_json::Value;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn text(v: &Value) -> String {
    match v {
        Value::String(s) => escape(s),
        Value::Null => "-".into(),
        other => escape(&other.to_string()),
    }
}

fn ms(v: &Value) -> String {
    v.as_f64().map_or("-".into(), |m| format!("{m:.2} ms"))
}

const STYLE: &str = r#"
body { font: 14px/1.4 system-ui, sans-serif; margin: 0 auto; max-width: 1200px; padding: 1em; color: #222; background: #fafafa; }
h1 { margin-bottom: 0.2em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em; }
.meta { color: #555; }
.pass { background: #fff; border: 1px solid #ddd; border-radius: 6px; margin: 1em 0; padding: 0.5em 1em; }
.pass h3 { margin: 0.3em 0; }
.reason { color: #444; }
.images { display: flex; flex-wrap: wrap; gap: 0.6em; }
figure { margin: 0; } figcaption { font-size: 12px; color: #555; max-width: 240px; }
img.thumb { max-width: 240px; max-height: 160px; border: 1px solid #bbb; cursor: zoom-in; background: repeating-conic-gradient(#ddd 0 25%, #fff 0 50%) 0 0 / 16px 16px; image-rendering: pixelated; }
table { border-collapse: collapse; font-size: 12px; margin: 0.4em 0; }
td, th { border: 1px solid #ddd; padding: 2px 6px; text-align: left; }
.bar-row { display: flex; align-items: center; gap: 0.5em; margin: 2px 0; }
.bar-label { width: 14em; text-align: right; font-size: 12px; }
.bar { background: #4a7bd0; height: 14px; min-width: 1px; }
#overlay { position: fixed; inset: 0; background: rgba(0,0,0,0.85); display: flex; align-items: center; justify-content: center; cursor: zoom-out; }
#overlay[hidden] { display: none; }
#overlay img { max-width: 95vw; max-height: 95vh; image-rendering: pixelated; }
"#;

const SCRIPT: &str = r#"
(function () {
  var overlay = document.getElementById('overlay');
  var big = overlay.querySelector('img');
  document.querySelectorAll('img.thumb').forEach(function (img) {
    img.addEventListener('click', function () { big.src = img.src; overlay.hidden = false; });
  });
  overlay.addEventListener('click', function () { overlay.hidden = true; big.removeAttribute('src'); });
  function mark(img) {
    img.dataset.loaded = img.complete && img.naturalWidth > 0 ? 'yes' : 'no';
    if (img.dataset.loaded !== 'yes') { console.error('image did not load: ' + img.getAttribute('src')); }
  }
  window.addEventListener('load', function () {
    document.querySelectorAll('img.thumb').forEach(mark);
    document.body.dataset.ready = 'yes';
  });
})();
"#;

fn figure(image: &Value) -> String {
    let png = text(&image["png"]);
    let exr = match image["exr"].as_str() {
        Some(exr) => format!(r#" · <a href="{}">EXR</a>"#, escape(exr)),
        None => String::new(),
    };
    format!(
        r#"<figure><img class="thumb" src="{png}" alt="{name}" loading="eager" data-loaded="pending"><figcaption>{name} · {w}x{h} · {format}{exr}</figcaption></figure>"#,
        name = text(&image["name"]),
        w = text(&image["width"]),
        h = text(&image["height"]),
        format = text(&image["format"]),
    )
}

/// The images, with mip levels past the first and a volume's single slices folded away (a
/// cube has dozens of levels; a volume shows as its strip).
fn images(list: &Value) -> String {
    let all = list.as_array().cloned().unwrap_or_default();
    let (first, finer): (Vec<&Value>, Vec<&Value>) =
        all.iter().partition(|i| i["level"].as_u64().unwrap_or(0) == 0 && i["role"].as_str() != Some("volume slice"));
    let shown: String = first.iter().map(|i| figure(i)).collect();
    if finer.is_empty() {
        return format!(r#"<div class="images">{shown}</div>"#);
    }
    let folded: String = finer.iter().map(|i| figure(i)).collect();
    format!(
        r#"<div class="images">{shown}</div><details><summary>{} more images: the other mip levels and volume slices</summary><div class="images">{folded}</div></details>"#,
        finer.len()
    )
}

fn table(headers: &[&str], rows: Vec<Vec<String>>) -> String {
    let head: String = headers.iter().map(|h| format!("<th>{h}</th>")).collect();
    let body: String = rows
        .iter()
        .map(|r| format!("<tr>{}</tr>", r.iter().map(|c| format!("<td>{c}</td>")).collect::<String>()))
        .collect();
    format!("<table><tr>{head}</tr>{body}</table>")
}

fn pass_article(p: &Value, id: &str) -> String {
    let draws = p["draws"].as_array().cloned().unwrap_or_default();
    let draw_rows = draws
        .iter()
        .map(|d| {
            vec![text(&d["mesh"]), text(&d["material"]), text(&d["pipeline"]), text(&d["count"]), text(&d["instances"])]
        })
        .collect();
    let barriers = p["barriers"].as_array().cloned().unwrap_or_default();
    let barrier_rows = barriers.iter().map(|b| vec![text(&b["image"]), text(&b["from"]), text(&b["to"])]).collect();
    let stats = &p["statistics"];
    let stats_html = if stats.is_object() {
        table(
            &["input primitives", "vertex invocations", "clipping primitives", "fragment invocations"],
            vec![vec![
                text(&stats["input_primitives"]),
                text(&stats["vertex_invocations"]),
                text(&stats["clipping_primitives"]),
                text(&stats["fragment_invocations"]),
            ]],
        )
    } else {
        String::new()
    };
    let detail = if p.get("draws").is_some() {
        format!(
            "{stats_html}<details><summary>{} draw(s)</summary>{}</details><details><summary>{} barrier(s) before the pass</summary>{}</details>",
            draws.len(),
            table(&["mesh", "material", "pipeline", "indices or vertices", "instances"], draw_rows),
            barriers.len(),
            table(&["image", "from", "to"], barrier_rows),
        )
    } else {
        String::new()
    };
    format!(
        r#"<article class="pass" id="{id}" data-pass="{name}"><h3>{name} <small>({kind}, {ms})</small></h3><p class="reason">{reason}</p>{images}{detail}</article>"#,
        name = text(&p["name"]),
        kind = text(&p["kind"]),
        ms = ms(&p["gpu_ms"]),
        reason = text(&p["reason"]),
        images = images(&p["images"]),
    )
}

fn timing_bars(passes: &[Value]) -> String {
    let max = passes.iter().filter_map(|p| p["gpu_ms"].as_f64()).fold(0.0f64, f64::max).max(1e-9);
    passes
        .iter()
        .map(|p| {
            let v = p["gpu_ms"].as_f64().unwrap_or(0.0);
            format!(
                r#"<div class="bar-row"><span class="bar-label">{}</span><span class="bar" style="width:{:.1}%"></span><span>{}</span></div>"#,
                text(&p["name"]),
                60.0 * v / max,
                ms(&p["gpu_ms"])
            )
        })
        .collect()
}

/// The page for a manifest (manifest::build).
pub fn page(manifest: &Value) -> String {
    let passes = manifest["passes"].as_array().cloned().unwrap_or_default();
    let once = manifest["once"].as_array().cloned().unwrap_or_default();
    let device = &manifest["device"];
    let settings = &manifest["settings"];
    let once_html: String = once.iter().enumerate().map(|(i, p)| pass_article(p, &format!("once-{i}"))).collect();
    let passes_html: String = passes.iter().enumerate().map(|(i, p)| pass_article(p, &format!("pass-{i}"))).collect();
    let skipped: String = manifest["plan"]["skipped"]
        .as_array()
        .map(|a| a.iter().map(|s| format!("<li>{}: {}</li>", text(&s["effect"]), text(&s["reason"]))).collect())
        .unwrap_or_default();
    let total: f64 = passes.iter().filter_map(|p| p["gpu_ms"].as_f64()).sum();
    let allocations = &manifest["allocations"];
    let alloc_rows = allocations["items"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|x| vec![text(&x["name"]), format!("{:.2} MiB", x["bytes"].as_f64().unwrap_or(0.0) / 1048576.0)])
                .collect()
        })
        .unwrap_or_default();
    format!(
        r#"<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>blinn capture: {scene}</title><style>{STYLE}</style></head>
<body>
<h1>{scene}</h1>
<p class="meta">{device} ({driver}), Vulkan {api} · {width}x{height}, {shading} shading, shadows {shadows}, environment {env} · blinn {version}</p>
<h2>Final frame</h2>
<div class="images">{frame}</div>
<h2>GPU time per pass <small>({total:.2} ms in all, timestamps)</small></h2>
{bars}
<h2>Once, when the renderer was made</h2>
{once_html}
<h2>Every frame, in order</h2>
{passes_html}
<h2>Skipped</h2>
<ul>{skipped}</ul>
<h2>Allocations <small>({alloc_total:.2} MiB live)</small></h2>
<details><summary>{alloc_count} allocation(s)</summary>{alloc_table}</details>
<div id="overlay" hidden><img alt="enlarged"></div>
<script>{SCRIPT}</script>
</body></html>
"#,
        scene = text(&manifest["scene"]),
        device = text(&device["name"]),
        driver = text(&device["driver_info"]),
        api = text(&device["api"]),
        width = text(&settings["width"]),
        height = text(&settings["height"]),
        shading = text(&settings["shading"]),
        shadows = text(&settings["shadows"]),
        env = text(&settings["env_map"]),
        version = text(&manifest["blinn"]),
        frame = figure(&manifest["frame"]),
        bars = timing_bars(&passes),
        alloc_total = allocations["total_bytes"].as_f64().unwrap_or(0.0) / 1048576.0,
        alloc_count = allocations["items"].as_array().map_or(0, Vec::len),
        alloc_table = table(&["name", "size"], alloc_rows),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn names_are_escaped_and_every_pass_gets_an_article() {
        let manifest = json!({
            "scene": "<script>alert(1)</script>",
            "device": {}, "settings": {}, "plan": {"skipped": []}, "allocations": {"items": []},
            "frame": {"name": "final frame", "png": "frame.png", "exr": "frame.exr", "width": 4, "height": 2, "format": "f"},
            "once": [],
            "passes": [
                {"name": "shadow: light 0", "kind": "shadow", "gpu_ms": 2.0, "images": [], "draws": [], "barriers": []},
                {"name": "forward", "kind": "forward", "gpu_ms": 4.0, "images": [], "draws": [], "barriers": []},
            ],
        });
        let html = page(&manifest);
        assert!(!html.contains("<script>alert"), "the scene name is escaped");
        assert_eq!(html.matches(r#"class="pass""#).count(), 2);
        assert!(html.contains(r#"data-pass="shadow: light 0""#));
        assert!(html.contains(r#"style="width:60.0%""#), "the slowest pass gets the longest bar");
    }
}
