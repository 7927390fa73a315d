//! The playground under hostile clients, over raw HTTP on loopback: each
//! abuse is answered with an error in its time bound (or a connection
//! closed), and after each the server still answers a plain request; the
//! server's memory returns under a bound once the heavy requests end.
//!
//! One test function: the server runs in this process, whose resident
//! memory the test reads.

use salt_playground::Limits;
use serde_json::{json, Value};
use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

const TIME: Duration = Duration::from_secs(2);
const READ_TIME: Duration = Duration::from_secs(1);
const MEMORY: usize = 64 << 20;

fn start() -> String {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let limits = Limits {
            body_bytes: 1 << 20,
            in_flight: 2,
            time: TIME,
            read_time: READ_TIME,
            connections: 16,
            memory: MEMORY,
        };
        salt_playground::serve(0, limits, |url| {
            tx.send(
                url.trim_start_matches("http://")
                    .trim_end_matches('/')
                    .to_string(),
            )
            .unwrap()
        })
        .unwrap();
    });
    rx.recv_timeout(Duration::from_secs(30)).unwrap()
}

/// (status, body) of what `request` (raw bytes) is answered.
fn raw(addr: &str, request: &[u8]) -> (u16, String) {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(60))).unwrap();
    s.write_all(request).unwrap();
    let mut out = Vec::new();
    let _ = s.read_to_end(&mut out);
    let text = String::from_utf8_lossy(&out).to_string();
    let status = text
        .split(' ')
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or(0);
    let body = text.split("\r\n\r\n").nth(1).unwrap_or("").to_string();
    (status, body)
}

/// (status, body) of a request with these extra header lines.
fn http_with(addr: &str, method: &str, path: &str, headers: &str, body: &str) -> (u16, String) {
    raw(
        addr,
        format!(
            "{method} {path} HTTP/1.1\r\nHost: {addr}\r\n{headers}Content-Length: {}\r\nConnection: close\r\n\r\n{body}",
            body.len()
        )
        .as_bytes(),
    )
}

/// (status, body) of a JSON request as the page sends it.
fn post(addr: &str, path: &str, body: &str) -> (u16, String) {
    http_with(
        addr,
        "POST",
        path,
        "Content-Type: application/json\r\n",
        body,
    )
}

fn job(source: &str, size: usize) -> String {
    json!({"source": source, "width": size, "height": size}).to_string()
}

/// The plain request every abuse is followed by.
fn still_answers(addr: &str) {
    let (status, body) = post(addr, "/api/compile", &job("surface s() { Ci = 1; }", 8));
    assert_eq!(status, 200, "{body}");
    assert!(body.contains("\"ok\":true"), "{body}");
}

fn within(t: Instant, limit: Duration, what: &str) {
    assert!(
        t.elapsed() < limit + Duration::from_secs(3),
        "{what}: {:?}",
        t.elapsed()
    );
}

/// This process's resident memory, in MiB.
fn rss_mib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        .unwrap()
        / 1024
}

#[test]
fn hostile_clients_get_errors_in_time_and_the_server_goes_on() {
    let addr = start();
    let rss_start = rss_mib();

    // Endless and slow shaders: the loop budget and the deadline.
    let t = Instant::now();
    let (status, body) = post(
        &addr,
        "/api/render",
        &job("surface s() { while (1) { Ci += 0.1; } }", 64),
    );
    assert!(matches!(status, 422 | 503), "{status} {body}");
    assert!(
        body.contains("loop") || body.contains("longer than"),
        "{body}"
    );
    within(t, TIME, "endless loop");
    let slow =
        "surface s() { float i, x = 0; for (i = 0; i < 5000; i += 1) x += noise(P * i); Ci = x; }";
    let t = Instant::now();
    let (status, body) = post(&addr, "/api/render", &job(slow, 512));
    assert_eq!(status, 503, "{body}");
    assert!(body.contains("longer than"), "{body}");
    within(t, TIME, "slow shader");
    still_answers(&addr);

    // Row 1-2: a format precision past the limit is a diagnostic, twice,
    // and the slots are free afterwards.
    for _ in 0..3 {
        let (status, body) = post(
            &addr,
            "/api/compile",
            &job(
                "surface s() { string q = format(\"%.2147483647f\", 1); Ci = 1; }",
                8,
            ),
        );
        assert_eq!(status, 200, "{body}");
        assert!(body.contains("more than 100 characters"), "{body}");
    }
    let (status, body) = post(
        &addr,
        "/api/debug",
        &json!({"source": "surface s() { printf(\"%.999999999f\", 1.5); Ci = 1; }",
                "width": 8, "height": 8, "x": 4, "y": 4})
        .to_string(),
    );
    assert_eq!(status, 422, "{body}");
    assert!(body.contains("more than 100 characters"), "{body}");
    still_answers(&addr);

    // Row 3: textures read no file (an image that exists, by absolute and
    // relative path and through a string parameter).
    let dir = std::env::temp_dir().join(format!("salt-playground-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let image = dir.join("white.png");
    image::RgbaImage::from_pixel(4, 4, image::Rgba([255, 255, 255, 255]))
        .save(&image)
        .unwrap();
    let names = [
        image.display().to_string(),
        format!("../../../../../../..{}", image.display()),
    ];
    for name in &names {
        let src =
            format!("surface s(string m = \"{name}\") {{ Ci = color texture(m, s, t); Oi = 1; }}");
        let (status, body) = post(&addr, "/api/compile", &job(&src, 8));
        assert_eq!(status, 200);
        assert!(
            body.contains("is not read: the playground reads no image files"),
            "{body}"
        );
        let (status, png) = post_png(&addr, &job(&src, 8));
        assert_eq!(status, 200);
        assert!(
            png.pixels().all(|p| p.0[..3] == [0, 0, 0]),
            "{name}: the image was read"
        );
        let src = format!("surface s() {{ Ci = color environment(\"{name}\", I); Oi = 1; }}");
        let (_, png) = post_png(&addr, &job(&src, 8));
        assert!(
            png.pixels().all(|p| p.0[..3] == [0, 0, 0]),
            "{name}: environment read it"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();

    // Row 4: Host names other than loopback (DNS rebinding), other
    // origins, other content types, no Host at all.
    let body = job("surface s() { Ci = 1; }", 8);
    let (status, _) = raw(
        &addr,
        format!("POST /api/compile HTTP/1.1\r\nHost: evil.example.com\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}", body.len()).as_bytes(),
    );
    assert_eq!(status, 403);
    let (status, _) = raw(
        &addr,
        b"GET / HTTP/1.1\r\nHost: evil.example.com:80\r\nConnection: close\r\n\r\n",
    );
    assert_eq!(status, 403);
    let (status, _) = raw(&addr, b"GET / HTTP/1.0\r\n\r\n");
    assert_eq!(status, 403);
    let own = format!("Content-Type: application/json\r\nOrigin: http://{addr}\r\n");
    for (headers, path, want) in [
        ("Content-Type: text/plain\r\n", "/api/compile", 415),
        (
            "Content-Type: application/json\r\nOrigin: http://evil.example.com\r\n",
            "/api/render",
            403,
        ),
        (own.as_str(), "/api/render", 200),
    ] {
        let (status, _) = http_with(&addr, "POST", path, headers, &body);
        assert_eq!(status, want, "{headers:?}");
    }
    still_answers(&addr);

    // Row 5: locals too large for the request's memory.
    let (status, body) = post(
        &addr,
        "/api/render",
        &job(
            "surface s() { color a[65536]; color b[65536]; a[3] = 1; b[4] = a[3]; Ci = b[4]; }",
            64,
        ),
    );
    assert_eq!(status, 413, "{body}");
    assert!(body.contains("working memory"), "{body}");
    still_answers(&addr);

    // Row 6: a debug trace of a long loop is capped.
    let long = "surface s() { float i, x = 0; for (i = 0; i < 999000; i += 1) x += 1; Ci = x; }";
    let (status, body) = post(
        &addr,
        "/api/debug",
        &json!({"source": long, "width": 4, "height": 4, "x": 2, "y": 2}).to_string(),
    );
    assert!(matches!(status, 200 | 503), "{status}");
    assert!(body.len() < 40 << 20, "{} bytes", body.len());
    if status == 200 {
        let v: Value = serde_json::from_str(&body).unwrap();
        let events = v["trace"]["events"].as_array().unwrap();
        assert!(events.len() <= salt_playground::service::MAX_TRACE_EVENTS + 2);
        assert_eq!(
            events.last().unwrap()["kind"],
            "truncated",
            "{}",
            events.len()
        );
    }
    still_answers(&addr);

    // Row 7: nested loops that would unroll to millions of copies.
    let mut nested = String::from("surface s() { float x = 0, i0, i1, i2, i3, i4, i5;\n");
    for k in 0..6 {
        nested.push_str(&format!("for (i{k} = 0; i{k} < 16; i{k} += 1)\n"));
    }
    nested.push_str("x += 1;\nCi = x; }\n");
    let t = Instant::now();
    let (status, _) = post(&addr, "/api/render", &job(&nested, 8));
    assert!(matches!(status, 200 | 503), "{status}");
    within(t, TIME, "nested loops");
    still_answers(&addr);

    // Row 8: many functions compile in time linear in their number.
    let mut many = String::new();
    for i in 0..8000 {
        many.push_str(&format!("float f{i}(float x) {{ return x + 1; }}\n"));
    }
    many.push_str("surface s() { Ci = f7(1); }\n");
    let t = Instant::now();
    let (status, body) = post(&addr, "/api/compile", &job(&many, 8));
    assert_eq!(status, 200, "{body}");
    assert!(body.contains("\"ok\":true"), "{body}");
    within(t, TIME, "many functions");

    // Row 12: a partial header then silence, a body a byte a second.
    let t = Instant::now();
    let mut s = TcpStream::connect(&addr).unwrap();
    s.write_all(b"POST /api/compile HTTP/1.1\r\nHost: ")
        .unwrap();
    s.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
    let mut buf = Vec::new();
    let _ = s.read_to_end(&mut buf);
    assert!(t.elapsed() < READ_TIME * 4, "{:?}", t.elapsed());
    let t = Instant::now();
    let mut s = TcpStream::connect(&addr).unwrap();
    let body = job("surface s() { Ci = 1; }", 8);
    write!(
        s,
        "POST /api/compile HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    )
    .unwrap();
    let mut dribble = s.try_clone().unwrap();
    std::thread::spawn(move || {
        for b in body.bytes() {
            if dribble.write_all(&[b]).is_err() {
                return;
            }
            std::thread::sleep(Duration::from_millis(300));
        }
    });
    s.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
    let mut answer = Vec::new();
    let _ = s.read_to_end(&mut answer);
    let answer = String::from_utf8_lossy(&answer).to_string();
    assert!(answer.starts_with("HTTP/1.1 408"), "{answer}");
    assert!(t.elapsed() < READ_TIME * 4, "{:?}", t.elapsed());
    // Many idle connections at once: they time out, and the server answers.
    let idle: Vec<TcpStream> = (0..32)
        .filter_map(|_| TcpStream::connect(&addr).ok())
        .collect();
    std::thread::sleep(READ_TIME * 2);
    drop(idle);
    still_answers(&addr);

    // Row 13: a long flat chain of one operator is not nesting.
    let sum = format!("surface s() {{ Ci = {}; }}", vec!["0.001"; 5000].join("+"));
    let (status, body) = post(&addr, "/api/compile", &job(&sum, 8));
    assert_eq!(status, 200);
    assert!(body.contains("\"ok\":true"), "{body}");

    // Row 14 and every route with wrong types.
    for bad in [
        json!({"source": "surface s() {}", "params": {"c": ["a", null, {}]}}),
        json!({"source": "surface s() {}", "params": [1, 2]}),
        json!({"source": "surface s() {}", "params": {"c": null}}),
        json!({"source": "surface s() {}", "params": {"c": [1, 2]}}),
        json!({"source": 5}),
        json!({"source": "surface s() {}", "width": "wide"}),
        json!({"source": "surface s() {}", "width": -3}),
        json!([1, 2]),
    ] {
        for route in ["/api/compile", "/api/render", "/api/frame", "/api/debug"] {
            let (status, body) = post(&addr, route, &bad.to_string());
            assert_eq!(status, 400, "{route} {bad}: {body}");
        }
    }
    let (status, _) = post(&addr, "/api/debug", &job("surface s() {}", 8));
    assert_eq!(status, 400, "debug without x, y");
    let (status, _) = post(&addr, "/api/nosuch", &job("surface s() {}", 8));
    assert_eq!(status, 404);
    let (status, _) = http_with(&addr, "GET", "/api/compile", "", "");
    assert_eq!(status, 405);
    let (status, _) = post(&addr, "/api/compile", &"x".repeat(1100 << 10));
    assert_eq!(status, 413);
    let (status, body) = post(&addr, "/api/compile", "{not json");
    assert_eq!(status, 400, "{body}");
    let deep = format!(
        "surface s() {{ Ci = {}1{}; }}",
        "(".repeat(5000),
        ")".repeat(5000)
    );
    let (status, body) = post(&addr, "/api/compile", &job(&deep, 8));
    assert_eq!(status, 200);
    assert!(body.contains("\"ok\":false"), "{body}");

    // Concurrent slow requests: at most `in_flight` run, the rest are
    // answered 503 at once, and every slot comes back.
    let handles: Vec<_> = (0..6)
        .map(|_| {
            let addr = addr.clone();
            std::thread::spawn(move || post(&addr, "/api/render", &job(slow, 256)).0)
        })
        .collect();
    let statuses: Vec<u16> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert!(statuses.iter().all(|s| *s == 503), "{statuses:?}");
    std::thread::sleep(TIME);
    still_answers(&addr);
    let (status, _) = post(&addr, "/api/render", &job("surface s() { Ci = 1; }", 64));
    assert_eq!(status, 200, "the slots came back");

    // The memory of the heavy requests is returned.
    let rss_end = rss_mib();
    assert!(
        rss_end < rss_start + 400,
        "{rss_end} MiB at the end, {rss_start} MiB at the start"
    );
}

/// The PNG a render request is answered with.
fn post_png(addr: &str, body: &str) -> (u16, image::RgbaImage) {
    let mut s = TcpStream::connect(addr).unwrap();
    write!(
        s,
        "POST /api/render HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    let mut out = Vec::new();
    s.read_to_end(&mut out).unwrap();
    let split = out.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
    let head = String::from_utf8_lossy(&out[..split]).to_string();
    let status = head.split(' ').nth(1).unwrap().parse().unwrap();
    let img = image::load_from_memory(&out[split + 4..])
        .unwrap_or_else(|e| panic!("{head}: {e}"))
        .to_rgba8();
    (status, img)
}
