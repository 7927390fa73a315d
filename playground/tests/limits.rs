//! The playground is a shader service: each limit answered with an error
//! in its time bound, and the server answering afterwards.

use salt_playground::Limits;
use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

const TIME: Duration = Duration::from_secs(2);

fn start() -> String {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let limits = Limits {
            body_bytes: 64 << 10,
            in_flight: 2,
            time: TIME,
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

/// (status, body) of one request.
fn http(addr: &str, method: &str, path: &str, body: &str) -> (u16, String) {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(60))).unwrap();
    write!(
        s,
        "{method} {path} HTTP/1.1\r\nHost: {addr}\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    let mut out = Vec::new();
    s.read_to_end(&mut out).unwrap();
    let text = String::from_utf8_lossy(&out).to_string();
    let status = text
        .split(' ')
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or(0);
    let body = text.split("\r\n\r\n").nth(1).unwrap_or("").to_string();
    (status, body)
}

fn job(source: &str, size: usize) -> String {
    serde_json::json!({"source": source, "width": size, "height": size}).to_string()
}

#[test]
fn hostile_requests_get_errors_in_time_and_the_server_goes_on() {
    let addr = start();

    // An endless loop: the interpreter's loop budget stops it.
    let t = Instant::now();
    let (status, body) = http(
        &addr,
        "POST",
        "/api/render",
        &job("surface s() { while (1) { Ci += 0.1; } }", 64),
    );
    eprintln!("endless loop: {status} in {:?}", t.elapsed());
    assert!(matches!(status, 422 | 503), "{status} {body}");
    assert!(
        body.contains("loop") || body.contains("longer than"),
        "{body}"
    );
    assert!(
        t.elapsed() < TIME + Duration::from_secs(3),
        "{:?}",
        t.elapsed()
    );

    // Bounded but slow work at the largest image: answered at the time
    // limit while the worker finishes in the background.
    let slow =
        "surface s() { float i, x = 0; for (i = 0; i < 5000; i += 1) x += noise(P * i); Ci = x; }";
    let t = Instant::now();
    let (status, body) = http(&addr, "POST", "/api/render", &job(slow, 512));
    eprintln!("slow shader: {status} in {:?}", t.elapsed());
    assert_eq!(status, 503, "{body}");
    assert!(body.contains("longer than"), "{body}");
    assert!(
        t.elapsed() < TIME + Duration::from_secs(3),
        "{:?}",
        t.elapsed()
    );

    // The page and a compile are still answered.
    let (status, body) = http(&addr, "GET", "/", "");
    assert_eq!(status, 200);
    assert!(body.contains("Salt playground"));
    let (status, body) = http(
        &addr,
        "POST",
        "/api/compile",
        &job("surface s() { Ci = 1; }", 8),
    );
    assert_eq!(status, 200, "{body}");
    assert!(body.contains("\"ok\":true"), "{body}");

    // Bad requests.
    let (status, _) = http(&addr, "POST", "/api/compile", &"x".repeat(70 << 10));
    assert_eq!(status, 413);
    let (status, body) = http(&addr, "POST", "/api/compile", "{not json");
    assert_eq!(status, 400, "{body}");
    let (status, body) = http(
        &addr,
        "POST",
        "/api/render",
        &job("surface s() {}", 100_000),
    );
    assert_eq!(status, 400, "{body}");
    assert!(body.contains("from 1 to 512"), "{body}");
    let (status, _) = http(&addr, "GET", "/etc/passwd", "");
    assert_eq!(status, 404);
    // Deep nesting: the compiler's limit, as a diagnostic.
    let deep = format!(
        "surface s() {{ Ci = {}1{}; }}",
        "(".repeat(5000),
        ")".repeat(5000)
    );
    let (status, body) = http(&addr, "POST", "/api/compile", &job(&deep, 8));
    assert_eq!(status, 200);
    assert!(body.contains("\"ok\":false"), "{body}");
}
