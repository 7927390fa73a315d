//! salt-playground: the local web server behind `salt playground`.
//!
//! One static page (`assets/`, embedded in the binary) with a CodeMirror
//! editor, and a JSON/binary API over the [`service`]:
//!
//! | request | answer |
//! |---|---|
//! | `GET /api/examples` | the gallery's surface shaders |
//! | `GET /api/language` | the words the editor highlights, from the compiler |
//! | `POST /api/compile` | diagnostics (line/column) and parameter sliders |
//! | `POST /api/frame` | WGSL and packed inputs: the page shades on WebGPU |
//! | `POST /api/render` | a PNG shaded by the interpreter (no WebGPU) |
//! | `POST /api/debug` | one pixel's trace and its first non-finite value |
//!
//! `axum`'s router on hyper's HTTP/1 connections, on a small tokio
//! runtime (a first version on `tiny_http` 0.12 left about one page load
//! in two hanging: its thread pool can queue a new connection behind a
//! browser's idle kept-alive socket). The server binds 127.0.0.1 only and
//! assumes every client may be hostile ([`Limits`]):
//! - a connection's request header must arrive within
//!   [`Limits::read_time`] (also the longest a kept-alive connection may
//!   stay idle), its body too; at most [`Limits::connections`] are open;
//! - a request whose `Host` is not a loopback name is refused (a page
//!   of another site reached through DNS rebinding), and so is an API
//!   request from another origin or not sent as `application/json` (which
//!   a page of another site cannot send without the browser asking first);
//! - each shading request runs on a blocking thread, at most
//!   [`Limits::in_flight`] at once (more are answered 503; a slot is a
//!   guard, freed on every path, panics included), is answered within
//!   [`Limits::time`] (the compiler and the interpreter stop themselves
//!   at that deadline, so a hostile shader holds a slot no longer), and
//!   shades within [`Limits::memory`] bytes of working memory.

pub mod service;

use axum::http::{header, HeaderMap};
use serde_json::Value;
use service::{Job, Reply};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// The bounds each connection and request runs under.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// Largest request body.
    pub body_bytes: usize,
    /// Shading requests running at once.
    pub in_flight: usize,
    /// Longest wait for an answer.
    pub time: Duration,
    /// Longest wait for a request's header (and for the next request on
    /// an idle connection), and for its whole body.
    pub read_time: Duration,
    /// Connections open at once (more are closed as they arrive).
    pub connections: usize,
    /// Working memory of one shading request (the interpreter's values
    /// and locals for the points it shades at once, and a debug trace).
    pub memory: usize,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            body_bytes: 1 << 20,
            in_flight: 2,
            time: Duration::from_secs(10),
            read_time: Duration::from_secs(10),
            connections: 64,
            memory: 512 << 20,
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
        accept(listener, app(limits), limits).await;
        Ok(())
    })
}

/// Serves each connection on its own task, within the connection limit
/// and the header timeout.
async fn accept(listener: tokio::net::TcpListener, app: axum::Router, limits: Limits) {
    use hyper_util::rt::{TokioIo, TokioTimer};
    let open = Arc::new(tokio::sync::Semaphore::new(limits.connections.max(1)));
    loop {
        let stream = match listener.accept().await {
            Ok((stream, _)) => stream,
            // Out of file descriptors, or a connection reset before it
            // was accepted: wait a little and go on.
            Err(_) => {
                tokio::time::sleep(Duration::from_millis(50)).await;
                continue;
            }
        };
        let Ok(permit) = open.clone().try_acquire_owned() else {
            drop(stream);
            continue;
        };
        let service = hyper_util::service::TowerToHyperService::new(app.clone());
        tokio::spawn(async move {
            let connection = hyper::server::conn::http1::Builder::new()
                .timer(TokioTimer::new())
                .header_read_timeout(limits.read_time)
                .serve_connection(TokioIo::new(stream), service);
            // A client that hangs up or times out ends its connection.
            let _ = connection.await;
            drop(permit);
        });
    }
}

/// The page and the API as one router (also what the tests serve).
pub fn app(limits: Limits) -> axum::Router {
    use axum::routing::{get, post};
    let busy = Arc::new(AtomicUsize::new(0));
    let page = |body: &'static str, content_type: &'static str| {
        get(move |headers: HeaderMap| async move {
            to_response(match refused(&headers, false) {
                Some(r) => r,
                None => text(body, content_type),
            })
        })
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
            get(|headers: HeaderMap| async move {
                if let Some(r) = refused(&headers, false) {
                    return to_response(r);
                }
                let list = EXAMPLES
                    .iter()
                    .map(|(n, s)| serde_json::json!({"name": n, "source": s}))
                    .collect();
                to_response(Reply::json(200, Value::Array(list)))
            }),
        )
        .route(
            "/api/language",
            get(|headers: HeaderMap| async move {
                to_response(match refused(&headers, false) {
                    Some(r) => r,
                    None => Reply::json(200, service::language()),
                })
            }),
        )
        .route(
            "/api/{request}",
            post(
                move |axum::extract::Path(request): axum::extract::Path<String>,
                      headers: HeaderMap,
                      body: axum::body::Body| {
                    let busy = busy.clone();
                    async move {
                        if let Some(r) = refused(&headers, true) {
                            return to_response(r);
                        }
                        let body = match read_body(body, limits).await {
                            Ok(b) => b,
                            Err(r) => return to_response(r),
                        };
                        to_response(shade(request, &body, limits, &busy).await)
                    }
                },
            ),
        )
        .fallback(|uri: axum::http::Uri| async move {
            to_response(Reply::error(404, format!("no such page: {uri}")))
        })
}

/// Whether `host` (a `Host` header's value, or an origin's authority)
/// names this machine's loopback interface.
fn loopback(host: &str) -> bool {
    let name = match host.strip_prefix('[') {
        Some(v6) => v6.split(']').next().unwrap_or(""),
        None => host.rsplit_once(':').map_or(host, |(name, _)| name),
    };
    matches!(name, "127.0.0.1" | "localhost" | "::1")
}

/// The answer to a request that must not be served: a `Host` that is not
/// loopback (DNS rebinding), and for the API (`api`) an `Origin` other
/// than the page's own or a body that is not declared JSON.
fn refused(headers: &HeaderMap, api: bool) -> Option<Reply> {
    let host = headers.get(header::HOST).and_then(|h| h.to_str().ok());
    let Some(host) = host.filter(|h| loopback(h)) else {
        return Some(Reply::error(
            403,
            "the playground answers requests to 127.0.0.1 or localhost only",
        ));
    };
    if !api {
        return None;
    }
    if let Some(origin) = headers.get(header::ORIGIN) {
        if origin.to_str().ok() != Some(&format!("http://{host}")) {
            return Some(Reply::error(
                403,
                "the playground's API answers its own page only (another origin sent this)",
            ));
        }
    }
    let json = headers
        .get(header::CONTENT_TYPE)
        .and_then(|c| c.to_str().ok())
        .and_then(|c| c.split(';').next())
        .is_some_and(|c| c.trim().eq_ignore_ascii_case("application/json"));
    if !json {
        return Some(Reply::error(
            415,
            "the playground's API takes `Content-Type: application/json` only",
        ));
    }
    None
}

/// The whole body, within the size limit and the read time.
async fn read_body(body: axum::body::Body, limits: Limits) -> Result<Vec<u8>, Reply> {
    let read = axum::body::to_bytes(body, limits.body_bytes);
    match tokio::time::timeout(limits.read_time, read).await {
        Ok(Ok(bytes)) => Ok(bytes.to_vec()),
        Ok(Err(_)) => Err(Reply::error(
            413,
            format!(
                "the request body is larger than {} bytes, or was cut off",
                limits.body_bytes
            ),
        )),
        Err(_) => Err(Reply::error(
            408,
            format!(
                "the request body took longer than {} s to arrive",
                limits.read_time.as_secs_f64()
            ),
        )),
    }
}

fn text(body: &str, content_type: &'static str) -> Reply {
    Reply {
        status: 200,
        content_type,
        body: body.as_bytes().to_vec(),
        path: None,
    }
}

/// One of the [`Limits::in_flight`] shading slots, given back when
/// dropped: when the work ends, returns an error or panics.
struct Slot(Arc<AtomicUsize>);

impl Slot {
    fn take(busy: &Arc<AtomicUsize>, most: usize) -> Option<Slot> {
        if busy.fetch_add(1, Ordering::SeqCst) >= most {
            busy.fetch_sub(1, Ordering::SeqCst);
            return None;
        }
        Some(Slot(busy.clone()))
    }
}

impl Drop for Slot {
    fn drop(&mut self) {
        // The last request to finish gives the memory it freed back to
        // the system, so an idle server holds none of a request's peak.
        if self.0.fetch_sub(1, Ordering::SeqCst) == 1 {
            release_free_memory();
        }
    }
}

/// Returns the allocator's free memory to the system (glibc keeps it for
/// reuse otherwise; the `salt` binary asks it to keep up to 256 MB).
fn release_free_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: `malloc_trim` only releases memory the allocator holds free.
    unsafe {
        libc::malloc_trim(0);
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
    // The compiler and the interpreter stop themselves at the deadline,
    // freeing the slot; the timeout below answers the request then.
    job.deadline = Some(std::time::Instant::now() + limits.time);
    job.memory = Some(limits.memory);
    let Some(slot) = Slot::take(busy, limits.in_flight) else {
        return Reply::error(
            503,
            format!(
                "{} shaders are running already; try again when one finishes",
                limits.in_flight
            ),
        );
    };
    let work = tokio::task::spawn_blocking(move || {
        let _slot = slot;
        match request.as_str() {
            "compile" => service::compile(&job),
            "render" => service::render_png(&job),
            "frame" => service::frame(&job),
            "debug" => match (body["x"].as_u64(), body["y"].as_u64()) {
                (Some(x), Some(y)) => service::debug(&job, x as usize, y as usize),
                _ => Reply::error(400, "a debug request needs \"x\" and \"y\""),
            },
            other => Reply::error(404, format!("no such request: /api/{other}")),
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_come_back_on_every_path_panics_included() {
        let busy = Arc::new(AtomicUsize::new(0));
        let a = Slot::take(&busy, 2).expect("a free slot");
        let b = Slot::take(&busy, 2).expect("a second one");
        assert!(Slot::take(&busy, 2).is_none(), "two at most");
        drop(a);
        let worker = std::thread::spawn(move || {
            let _slot = b;
            panic!("a request that panics");
        });
        assert!(worker.join().is_err());
        assert_eq!(busy.load(Ordering::SeqCst), 0);
        assert!(Slot::take(&busy, 2).is_some());
    }

    #[test]
    fn only_loopback_hosts_and_the_page_s_own_origin_are_served() {
        for host in ["127.0.0.1:8080", "localhost:1", "[::1]:80", "localhost"] {
            assert!(loopback(host), "{host}");
        }
        for host in ["evil.example.com", "127.0.0.1.evil.com:80", "[::2]:80", ""] {
            assert!(!loopback(host), "{host}");
        }
        let headers = |pairs: &[(&'static str, &str)]| {
            let mut h = HeaderMap::new();
            for (k, v) in pairs {
                h.insert(*k, v.parse().unwrap());
            }
            h
        };
        let page = headers(&[("host", "127.0.0.1:9")]);
        assert!(refused(&page, false).is_none());
        assert_eq!(refused(&page, true).map(|r| r.status), Some(415));
        let api = headers(&[
            ("host", "127.0.0.1:9"),
            ("content-type", "application/json; charset=utf-8"),
            ("origin", "http://127.0.0.1:9"),
        ]);
        assert!(refused(&api, true).is_none());
        let other_port = headers(&[
            ("host", "127.0.0.1:9"),
            ("content-type", "application/json"),
            ("origin", "http://127.0.0.1:10"),
        ]);
        assert_eq!(refused(&other_port, true).map(|r| r.status), Some(403));
    }
}
