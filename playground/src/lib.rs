//! salt-playground: the local web server behind `salt playground`.
//!
//! One static page (`assets/`, embedded in the binary) with a CodeMirror
//! editor, and a JSON/binary API over the [`service`]:
//!
//! | request | answer |
//! |---|---|
//! | `GET /api/examples` | the gallery's surface shaders |
//! | `POST /api/compile` | diagnostics (line/column) and parameter sliders |
//! | `POST /api/frame` | WGSL and packed inputs: the page shades on WebGPU |
//! | `POST /api/render` | a PNG shaded by the interpreter (no WebGPU) |
//! | `POST /api/debug` | one pixel's trace and its first non-finite value |
//!
//! `axum` on a small tokio runtime serves it (a first version on
//! `tiny_http` 0.12 left about one page load in two hanging: its thread
//! pool can queue a new connection behind a browser's idle kept-alive
//! socket). The server binds 127.0.0.1 only. Each shading request runs on
//! a blocking thread, at most [`Limits::in_flight`] at once (more are
//! answered 503), and is answered within [`Limits::time`]: the
//! interpreter stops at that deadline (`RunOptions::deadline`) and the
//! request gets a 503, so a hostile shader can neither hang the server
//! nor hold a slot past its time.

pub mod service;

use serde_json::Value;
use service::{Job, Reply};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// The bounds each request runs under.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// Largest request body.
    pub body_bytes: usize,
    /// Shading requests running at once.
    pub in_flight: usize,
    /// Longest wait for an answer.
    pub time: Duration,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            body_bytes: 1 << 20,
            in_flight: 2,
            time: Duration::from_secs(10),
        }
    }
}

const INDEX: &str = include_str!("../assets/index.html");
const APP: &str = include_str!("../assets/app.js");
const STYLE: &str = include_str!("../assets/style.css");
const CODEMIRROR_JS: &str = include_str!("../assets/vendor/codemirror/codemirror.js");
const CODEMIRROR_CSS: &str = include_str!("../assets/vendor/codemirror/codemirror.css");
const CLIKE_JS: &str = include_str!("../assets/vendor/codemirror/clike.js");

/// The gallery's surface shaders (their includes are stdlib headers).
const EXAMPLES: &[(&str, &str)] = &[
    ("marble", include_str!("../../examples/marble.sl")),
    ("wood", include_str!("../../examples/wood.sl")),
    ("clouds", include_str!("../../examples/clouds.sl")),
    ("spots", include_str!("../../examples/spots.sl")),
    ("checker", include_str!("../../examples/checker.sl")),
    ("turbulence", include_str!("../../examples/turbulence.sl")),
    ("noise3d", include_str!("../../examples/noise3d.sl")),
    ("screen", include_str!("../../examples/screen.sl")),
    ("plastic", include_str!("../../examples/plastic.sl")),
    ("matte", include_str!("../../examples/matte.sl")),
];

/// Serves on 127.0.0.1:`port` (0: any free port) until the process ends;
/// `ready` is told the address once the socket is bound.
pub fn serve(port: u16, limits: Limits, ready: impl FnOnce(&str)) -> Result<(), String> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .max_blocking_threads(limits.in_flight.max(1) + 2)
        .enable_all()
        .build()
        .map_err(|e| format!("error: cannot start the server's runtime: {e}"))?;
    runtime.block_on(async move {
        let listener = tokio::net::TcpListener::bind(("127.0.0.1", port))
            .await
            .map_err(|e| format!("error: cannot listen on 127.0.0.1:{port}: {e}"))?;
        let addr = listener
            .local_addr()
            .map_err(|e| format!("error: no local address: {e}"))?;
        ready(&format!("http://{addr}/"));
        axum::serve(listener, app(limits))
            .await
            .map_err(|e| format!("error: the playground server stopped: {e}"))
    })
}

/// The page and the API as one router (also what the tests serve).
pub fn app(limits: Limits) -> axum::Router {
    use axum::routing::{get, post};
    let busy = Arc::new(AtomicUsize::new(0));
    let page = |body: &'static str, content_type: &'static str| {
        get(move || async move { to_response(text(body, content_type)) })
    };
    axum::Router::new()
        .route("/", page(INDEX, "text/html; charset=utf-8"))
        .route("/app.js", page(APP, "text/javascript"))
        .route("/style.css", page(STYLE, "text/css"))
        .route(
            "/vendor/codemirror.js",
            page(CODEMIRROR_JS, "text/javascript"),
        )
        .route("/vendor/codemirror.css", page(CODEMIRROR_CSS, "text/css"))
        .route("/vendor/clike.js", page(CLIKE_JS, "text/javascript"))
        .route(
            "/api/examples",
            get(|| async {
                let list = EXAMPLES
                    .iter()
                    .map(|(n, s)| serde_json::json!({"name": n, "source": s}))
                    .collect();
                to_response(Reply::json(200, Value::Array(list)))
            }),
        )
        .route(
            "/api/{request}",
            post(
                move |axum::extract::Path(request): axum::extract::Path<String>,
                      body: axum::body::Bytes| {
                    let busy = busy.clone();
                    async move { to_response(shade(request, &body, limits, &busy).await) }
                },
            ),
        )
        .fallback(|uri: axum::http::Uri| async move {
            to_response(Reply::error(404, format!("no such page: {uri}")))
        })
        .layer(axum::extract::DefaultBodyLimit::max(limits.body_bytes))
}

fn text(body: &str, content_type: &'static str) -> Reply {
    Reply {
        status: 200,
        content_type,
        body: body.as_bytes().to_vec(),
        path: None,
    }
}

/// Runs a shading request on a blocking thread within the limits.
async fn shade(request: String, body: &[u8], limits: Limits, busy: &Arc<AtomicUsize>) -> Reply {
    let body: Value = match serde_json::from_slice(body) {
        Ok(v) => v,
        Err(e) => return Reply::error(400, format!("bad JSON: {e}")),
    };
    let mut job = match Job::parse(&body) {
        Ok(j) => j,
        Err(e) => return Reply::error(400, e),
    };
    // The interpreter stops itself at the limit, freeing the slot; the
    // timeout below also bounds what runs outside it (compiling).
    job.deadline = Some(std::time::Instant::now() + limits.time);
    if busy.fetch_add(1, Ordering::SeqCst) >= limits.in_flight {
        busy.fetch_sub(1, Ordering::SeqCst);
        return Reply::error(
            503,
            format!(
                "{} shaders are running already; try again when one finishes",
                limits.in_flight
            ),
        );
    }
    let worker_busy = busy.clone();
    let work = tokio::task::spawn_blocking(move || {
        let reply = match request.as_str() {
            "compile" => service::compile(&job),
            "render" => service::render_png(&job),
            "frame" => service::frame(&job),
            "debug" => match (body["x"].as_u64(), body["y"].as_u64()) {
                (Some(x), Some(y)) => service::debug(&job, x as usize, y as usize),
                _ => Reply::error(400, "a debug request needs \"x\" and \"y\""),
            },
            other => Reply::error(404, format!("no such request: /api/{other}")),
        };
        worker_busy.fetch_sub(1, Ordering::SeqCst);
        reply
    });
    match tokio::time::timeout(limits.time, work).await {
        Ok(Ok(reply)) => reply,
        Ok(Err(e)) => Reply::error(500, format!("the request failed: {e}")),
        Err(_) => Reply::error(
            503,
            format!(
                "the shader took longer than {} s (the playground's limit per request)",
                limits.time.as_secs_f64()
            ),
        ),
    }
}

fn to_response(reply: Reply) -> axum::response::Response {
    use axum::http::{header, HeaderValue, StatusCode};
    let mut response = axum::response::Response::new(axum::body::Body::from(reply.body));
    *response.status_mut() =
        StatusCode::from_u16(reply.status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR);
    let headers = response.headers_mut();
    headers.insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static(reply.content_type),
    );
    if let Some(path) = reply.path {
        headers.insert("x-salt-path", HeaderValue::from_static(path));
    }
    response
}
