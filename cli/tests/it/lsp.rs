//! `salt lsp` driven over stdio with the messages an editor sends, and by
//! a real client: Neovim's built-in LSP client, headless.

use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::time::Duration;

/// How long any one answer may take before the test fails (never hangs).
const ANSWER_WITHIN: Duration = Duration::from_secs(30);

struct Client {
    child: Child,
    stdin: ChildStdin,
    messages: Receiver<Value>,
    next_id: i64,
}

impl Client {
    fn start() -> Client {
        let mut child = Command::new(env!("CARGO_BIN_EXE_salt"))
            .arg("lsp")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("salt lsp starts");
        let stdin = child.stdin.take().unwrap();
        let stdout = child.stdout.take().unwrap();
        let (tx, messages) = channel();
        std::thread::spawn(move || {
            let mut r = BufReader::new(stdout);
            loop {
                let mut len = None;
                loop {
                    let mut line = String::new();
                    if r.read_line(&mut line).unwrap_or(0) == 0 {
                        return;
                    }
                    let line = line.trim_end();
                    if line.is_empty() {
                        break;
                    }
                    if let Some(v) = line.strip_prefix("Content-Length: ") {
                        len = v.parse::<usize>().ok();
                    }
                }
                let mut body = vec![0; len.expect("Content-Length header")];
                if r.read_exact(&mut body).is_err() {
                    return;
                }
                if tx.send(serde_json::from_slice(&body).unwrap()).is_err() {
                    return;
                }
            }
        });
        Client {
            child,
            stdin,
            messages,
            next_id: 1,
        }
    }

    fn send(&mut self, v: Value) {
        let body = v.to_string();
        write!(self.stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).unwrap();
        self.stdin.flush().unwrap();
    }

    /// Writes bytes as they are (a hostile client's frames).
    fn send_raw(&mut self, bytes: &[u8]) {
        self.stdin.write_all(bytes).unwrap();
        self.stdin.flush().unwrap();
    }

    /// `initialize` and `initialized`.
    fn initialize(&mut self) {
        let init = self.request("initialize", json!({"processId": null, "capabilities": {}}));
        assert_eq!(init["serverInfo"]["name"], "salt");
        self.notify("initialized", json!({}));
    }

    /// Sends a request and returns the whole response (result or error;
    /// notifications that arrive first are skipped).
    fn call(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.send(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        loop {
            let m = self.next();
            if m["id"] == json!(id) {
                return m;
            }
        }
    }

    /// The exit code once the server has exited by itself.
    fn exit_code(&mut self) -> i32 {
        let start = std::time::Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return status.code().expect("an exit code, not a signal");
            }
            assert!(start.elapsed() < ANSWER_WITHIN, "salt lsp did not exit");
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// The server's resident memory, in MiB.
    fn rss_mib(&self) -> u64 {
        let status = std::fs::read_to_string(format!("/proc/{}/status", self.child.id())).unwrap();
        let kb: u64 = status
            .lines()
            .find_map(|l| l.strip_prefix("VmRSS:"))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
            .unwrap();
        kb / 1024
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.send(json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    /// Sends a request and returns its result (notifications that arrive
    /// first are skipped).
    fn request(&mut self, method: &str, params: Value) -> Value {
        let m = self.call(method, params);
        assert!(m.get("error").is_none(), "{method} failed: {m}");
        m["result"].clone()
    }

    fn next(&mut self) -> Value {
        self.messages
            .recv_timeout(ANSWER_WITHIN)
            .expect("the server answers in time")
    }

    /// The next diagnostics published for `uri`.
    fn diagnostics_for(&mut self, uri: &str) -> Vec<Value> {
        loop {
            let m = self.next();
            if m["method"] == "textDocument/publishDiagnostics" && m["params"]["uri"] == uri {
                return m["params"]["diagnostics"].as_array().unwrap().clone();
            }
        }
    }
}

impl Drop for Client {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The labels of a completion answer.
fn completion_labels(items: &Value) -> Vec<&str> {
    items
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["label"].as_str().unwrap())
        .collect()
}

fn workspace(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("salt-lsp-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("include")).unwrap();
    std::fs::write(dir.join("salt.toml"), "include_dirs = [\"include\"]\n").unwrap();
    std::fs::write(
        dir.join("include/rings.h"),
        "#define RINGS 8\nfloat ringfn(float r) { return mod(r * RINGS, 1); }\n",
    )
    .unwrap();
    dir
}

fn uri(path: &Path) -> String {
    format!("file://{}", path.display())
}

/// The shader the tests edit: line 5 (0-based 4) has an unknown name.
const BROKEN: &str = "#include \"rings.h\"\nsurface\nwood(float Kd = 0.5)\n{\n    float r = ringfn(s) * Kdd;\n    Ci = Cs * r * noise(\"perlin02\", P);\n}\n";

#[test]
fn editor_session_over_stdio() {
    let dir = workspace("stdio");
    let file = dir.join("wood.sl");
    let doc = uri(&file);
    let mut c = Client::start();
    let init = c.request(
        "initialize",
        json!({"processId": null, "rootUri": uri(&dir), "capabilities": {}}),
    );
    assert_eq!(init["capabilities"]["hoverProvider"], true, "{init}");
    assert_eq!(init["serverInfo"]["name"], "salt");
    c.notify("initialized", json!({}));

    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": doc, "languageId": "rsl", "version": 1, "text": BROKEN}}),
    );
    let diags = c.diagnostics_for(&doc);
    assert_eq!(diags.len(), 1, "{diags:?}");
    assert_eq!(diags[0]["severity"], 1);
    assert!(
        diags[0]["message"]
            .as_str()
            .unwrap()
            .contains("unknown identifier `Kdd`"),
        "{diags:?}"
    );
    let col = BROKEN.lines().nth(4).unwrap().find("Kdd").unwrap();
    assert_eq!(
        diags[0]["range"],
        json!({"start": {"line": 4, "character": col}, "end": {"line": 4, "character": col + 3}})
    );

    // Two quick edits: one compile after the second, with no errors.
    let fixed = BROKEN.replace("Kdd", "Kd");
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": doc, "version": 2},
               "contentChanges": [{"text": BROKEN.replace("Kdd", "K")}]}),
    );
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": doc, "version": 3}, "contentChanges": [{"text": fixed}]}),
    );
    let m = loop {
        let m = c.next();
        if m["method"] == "textDocument/publishDiagnostics" && m["params"]["uri"] == doc {
            break m;
        }
    };
    assert_eq!(
        m["params"]["version"], 3,
        "the first edit was debounced: {m}"
    );
    assert_eq!(m["params"]["diagnostics"], json!([]));

    let pos = |needle: &str, delta: usize| {
        let (line, text) = fixed
            .lines()
            .enumerate()
            .find(|(_, l)| l.contains(needle))
            .unwrap();
        json!({"line": line, "character": text.find(needle).unwrap() + delta})
    };
    let hover = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": doc}, "position": pos("Kd;", 1)}),
    );
    let text = hover["contents"]["value"].as_str().unwrap();
    assert!(text.contains("float Kd = 0.5"), "{text}");
    let hover = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": doc}, "position": pos("noise(", 2)}),
    );
    assert!(
        hover["contents"]["value"]
            .as_str()
            .unwrap()
            .contains("Noise in [0, 1]"),
        "{hover}"
    );

    // A function from the included header, and the #include itself.
    let def = c.request(
        "textDocument/definition",
        json!({"textDocument": {"uri": doc}, "position": pos("ringfn", 2)}),
    );
    let header = uri(&dir.join("include/rings.h").canonicalize().unwrap());
    let header_as_read = uri(&dir.join("include/rings.h"));
    assert!(
        def["uri"] == header || def["uri"] == header_as_read,
        "{def}"
    );
    assert_eq!(def["range"]["start"], json!({"line": 1, "character": 6}));
    let def = c.request(
        "textDocument/definition",
        json!({"textDocument": {"uri": doc}, "position": {"line": 0, "character": 3}}),
    );
    assert_eq!(def["uri"], header, "{def}");

    let items = c.request(
        "textDocument/completion",
        json!({"textDocument": {"uri": doc}, "position": pos("perlin02", 3)}),
    );
    let labels = completion_labels(&items);
    assert!(
        labels.contains(&"perlin02") && labels.contains(&"olano"),
        "{labels:?}"
    );
    let items = c.request(
        "textDocument/completion",
        json!({"textDocument": {"uri": doc}, "position": pos("Ci =", 0)}),
    );
    let labels = completion_labels(&items);
    for want in ["r", "Kd", "Ci", "Cs", "smoothstep", "ringfn", "RINGS"] {
        assert!(labels.contains(&want), "{want} missing from {labels:?}");
    }
    assert!(!labels.contains(&"Cl"), "Cl belongs to light shaders");

    let symbols = c.request(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": doc}}),
    );
    assert_eq!(symbols[0]["name"], "wood", "{symbols}");
    assert_eq!(symbols[0]["children"][0]["name"], "Kd");

    assert_eq!(c.request("shutdown", Value::Null), Value::Null);
    c.notify("exit", Value::Null);
    let start = std::time::Instant::now();
    loop {
        if let Some(status) = c.child.try_wait().unwrap() {
            assert!(status.success(), "{status}");
            break;
        }
        assert!(start.elapsed() < ANSWER_WITHIN, "salt lsp did not exit");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Neovim's own LSP client (0.7 or later) opens a shader with an error and
/// must receive the diagnostic at the right line and column. Skipped
/// without `nvim` unless SALT_REQUIRE_CLIENTS is set (CI sets it).
#[test]
fn neovim_receives_the_diagnostic() {
    if Command::new("nvim").arg("--version").output().is_err() {
        assert!(
            std::env::var_os("SALT_REQUIRE_CLIENTS").is_none(),
            "SALT_REQUIRE_CLIENTS is set but nvim is not installed"
        );
        eprintln!("skipped: no nvim");
        return;
    }
    let dir = workspace("nvim");
    let file = dir.join("wood.sl");
    std::fs::write(&file, BROKEN).unwrap();
    let result = dir.join("result.txt");
    let script = dir.join("client.lua");
    std::fs::write(
        &script,
        format!(
            r#"
local client = vim.lsp.start_client({{
  name = "salt",
  cmd = {{ "{salt}", "lsp" }},
  root_dir = "{dir}",
}})
vim.cmd("edit {file}")
vim.lsp.buf_attach_client(0, client)
local ok = vim.wait(20000, function() return #vim.diagnostic.get(0) > 0 end, 50)
local out = io.open("{result}", "w")
for _, d in ipairs(vim.diagnostic.get(0)) do
  out:write(string.format("%d:%d:%s\n", d.lnum, d.col, d.message:gsub("\n.*", "")))
end
if not ok then out:write("timeout\n") end
out:close()
vim.lsp.stop_client(client)
vim.wait(5000, function() return vim.lsp.client_is_stopped(client) end, 20)
vim.cmd("qall!")
"#,
            salt = env!("CARGO_BIN_EXE_salt"),
            dir = dir.display(),
            file = file.display(),
            result = result.display(),
        ),
    )
    .unwrap();
    let mut nvim = Command::new("nvim")
        .args(["--headless", "--clean", "-n", "-u", "NONE", "-S"])
        .arg(&script)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .spawn()
        .expect("nvim starts");
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(s) = nvim.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > Duration::from_secs(60) {
            let _ = nvim.kill();
            panic!("nvim did not finish");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(status.success(), "{status}");
    let got = std::fs::read_to_string(&result).unwrap();
    let col = BROKEN.lines().nth(4).unwrap().find("Kdd").unwrap();
    assert_eq!(got, format!("4:{col}:unknown identifier `Kdd`\n"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A request every abuse below is followed by: the server must still
/// answer it (null: the document is not open).
fn still_answers(c: &mut Client) {
    let r = c.call(
        "textDocument/hover",
        json!({"textDocument": {"uri": "file:///nowhere.sl"}, "position": {"line": 0, "character": 0}}),
    );
    assert_eq!(r["result"], Value::Null, "{r}");
}

/// The next message, which must be an error answer with a null id.
fn error_answer(c: &mut Client) -> (i64, String) {
    let m = c.next();
    assert_eq!(m["id"], Value::Null, "{m}");
    (
        m["error"]["code"].as_i64().unwrap(),
        m["error"]["message"].as_str().unwrap().to_string(),
    )
}

#[test]
fn malformed_frames_are_answered_and_the_server_goes_on() {
    let mut c = Client::start();
    c.initialize();
    let frame = |body: &str| format!("Content-Length: {}\r\n\r\n{body}", body.len());
    let cases: Vec<(Vec<u8>, i64)> = vec![
        (frame("{not json").into_bytes(), -32700),
        (
            b"Content-Length: 4\r\n\r\n\xff\xfe\xfd\xfc".to_vec(),
            -32700,
        ),
        (
            frame("[{\"jsonrpc\":\"2.0\",\"id\":1,\"method\":\"x\"}]").into_bytes(),
            -32600,
        ),
        (b"Content-Length: lots\r\n\r\n".to_vec(), -32700),
        // Without a length the body is read as headers, up to the next
        // frame's header.
        (
            b"Content-Type: application/json\r\n\r\n{\"jsonrpc\":\"2.0\"}".to_vec(),
            -32700,
        ),
        (
            b"Content-Length: 18446744073709551615\r\n\r\n".to_vec(),
            -32700,
        ),
        (b"Content-Length: 99999999999\r\n\r\n".to_vec(), -32700),
    ];
    for (bad, code) in cases {
        c.send_raw(&bad);
        let (got, message) = error_answer(&mut c);
        assert_eq!(got, code, "{}: {message}", String::from_utf8_lossy(&bad));
        still_answers(&mut c);
    }
    // LF-only headers are read.
    let body = json!({"jsonrpc": "2.0", "id": 900, "method": "textDocument/hover",
        "params": {"textDocument": {"uri": "file:///nowhere.sl"}, "position": {"line": 0, "character": 0}}})
    .to_string();
    c.send_raw(format!("Content-Length: {}\n\n{body}", body.len()).as_bytes());
    assert_eq!(c.next()["id"], 900);
    // A length of 2,000,000,000 is neither allocated nor waited for whole:
    // the frame is past the limit, and its bytes are skipped as they come.
    let before = c.rss_mib();
    c.send_raw(b"Content-Length: 2000000000\r\n\r\n");
    let (code, _) = error_answer(&mut c);
    assert_eq!(code, -32700);
    still_answers(&mut c);
    assert!(
        c.rss_mib() < before + 64,
        "{} MiB after, {before} before",
        c.rss_mib()
    );
    assert_eq!(c.call("shutdown", Value::Null)["result"], Value::Null);
    c.notify("exit", Value::Null);
    assert_eq!(c.exit_code(), 0);
}

#[test]
fn the_lifecycle_is_lsp_3_17s() {
    // A request before `initialize`: ServerNotInitialized.
    let mut c = Client::start();
    let r = c.call("textDocument/hover", json!({}));
    assert_eq!(r["error"]["code"], -32002, "{r}");
    // Between `initialize` and `initialized` requests are answered.
    let init = c.request("initialize", json!({"processId": null, "capabilities": {}}));
    assert!(init["capabilities"].is_object());
    still_answers(&mut c);
    c.notify("initialized", json!({}));
    // A second `initialize` is refused.
    assert_eq!(
        c.call("initialize", json!({"capabilities": {}}))["error"]["code"],
        -32600
    );
    // After `shutdown`: InvalidRequest, then `exit` is a clean exit.
    assert_eq!(c.call("shutdown", Value::Null)["result"], Value::Null);
    let r = c.call(
        "textDocument/hover",
        json!({"textDocument": {"uri": "file:///x.sl"}, "position": {"line": 0, "character": 0}}),
    );
    assert_eq!(r["error"]["code"], -32600, "{r}");
    c.notify("exit", Value::Null);
    assert_eq!(c.exit_code(), 0);

    // `exit` without `shutdown`: exit code 1.
    let mut c = Client::start();
    c.initialize();
    c.notify("exit", Value::Null);
    assert_eq!(c.exit_code(), 1);
}

/// A document whose analysis takes a while: four shaders that each
/// inline until the compiler's size limit.
fn heavy_document() -> String {
    let mut src = String::from("float f0(float x) { return noise(x) + x; }\n");
    for i in 1..18 {
        src.push_str(&format!(
            "float f{i}(float x) {{ return f{}(x) + f{}(x * 2); }}\n",
            i - 1,
            i - 1
        ));
    }
    for k in 0..4 {
        src.push_str(&format!("surface heavy{k}() {{ Ci = f17(s + {k}); }}\n"));
    }
    src
}

#[test]
fn a_heavy_document_delays_no_other_and_changes_recompile_their_own() {
    let dir = workspace("heavy");
    let heavy = uri(&dir.join("heavy.sl"));
    let light = uri(&dir.join("light.sl"));
    let other = uri(&dir.join("other.sl"));
    let mut c = Client::start();
    c.initialize();
    let open = |c: &mut Client, uri: &str, text: &str| {
        c.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": uri, "languageId": "rsl", "version": 1, "text": text}}),
        );
    };
    let light_text = "surface small(float Kd = 0.5) {\n    Ci = Kd;\n}\n";
    open(&mut c, &light, light_text);
    open(&mut c, &other, "surface other() { Ci = 1; }\n");
    // Both light documents are published once.
    let mut seen = HashSetOf::default();
    while !(seen.has(&light) && seen.has(&other)) {
        let m = c.next();
        if m["method"] == "textDocument/publishDiagnostics" {
            seen.add(m["params"]["uri"].as_str().unwrap());
        }
    }
    open(&mut c, &heavy, &heavy_document());
    // A hover in the light document is answered before the heavy one's
    // analysis ends.
    let id = 77;
    c.send(
        json!({"jsonrpc": "2.0", "id": id, "method": "textDocument/hover",
        "params": {"textDocument": {"uri": light}, "position": {"line": 1, "character": 10}}}),
    );
    let mut heavy_published = false;
    let hover = loop {
        let m = c.next();
        if m["id"] == id {
            break m;
        }
        if m["params"]["uri"] == heavy {
            heavy_published = true;
        }
    };
    assert!(!heavy_published, "the hover waited for the heavy document");
    let text = hover["result"]["contents"]["value"].as_str();
    assert!(text.is_some_and(|t| t.contains("Kd")), "{hover}");
    // One change to the light document publishes it and nothing else.
    while !heavy_published {
        let m = c.next();
        heavy_published = m["params"]["uri"] == heavy;
    }
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": light, "version": 2},
               "contentChanges": [{"text": "surface small() { Ci = nosuch; }\n"}]}),
    );
    let diags = c.diagnostics_for(&light);
    assert_eq!(diags.len(), 1, "{diags:?}");
    // Nothing else is published in the next second.
    let quiet = c.messages.recv_timeout(Duration::from_secs(1));
    assert!(quiet.is_err(), "{quiet:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The URIs seen so far.
#[derive(Default)]
struct HashSetOf(std::collections::HashSet<String>);

impl HashSetOf {
    fn add(&mut self, s: &str) {
        self.0.insert(s.to_string());
    }
    fn has(&self, s: &str) -> bool {
        self.0.contains(s)
    }
}

#[test]
fn untitled_documents_and_huge_buffers_get_valid_answers() {
    let mut c = Client::start();
    c.initialize();
    let untitled = "untitled:Untitled-1";
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": untitled, "languageId": "rsl", "version": 1,
               "text": "#include \"inc/h.h\"\nsurface s() { Ci = 1; }\n"}}),
    );
    let diags = c.diagnostics_for(untitled);
    assert!(
        diags[0]["message"].as_str().unwrap().contains("inc/h.h"),
        "{diags:?}"
    );
    let def = c.request(
        "textDocument/definition",
        json!({"textDocument": {"uri": untitled}, "position": {"line": 0, "character": 12}}),
    );
    if !def.is_null() {
        let target = def["uri"].as_str().unwrap();
        assert!(target.starts_with("file:///"), "{def}");
    }
    // A buffer past the limit: one diagnostic saying so, no analysis.
    let big = format!("surface s() {{ Ci = 1; }}\n{}", "// x\n".repeat(17 << 18));
    let doc = "file:///tmp/salt-lsp-big.sl";
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": doc, "languageId": "rsl", "version": 1, "text": big}}),
    );
    let diags = c.diagnostics_for(doc);
    assert_eq!(diags.len(), 1);
    assert!(
        diags[0]["message"]
            .as_str()
            .unwrap()
            .contains("more than the 16777216"),
        "{diags:?}"
    );
    still_answers(&mut c);
}
