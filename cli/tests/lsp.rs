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

    fn notify(&mut self, method: &str, params: Value) {
        self.send(json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    /// Sends a request and returns its result (notifications that arrive
    /// first are skipped).
    fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.send(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        loop {
            let m = self.next();
            if m["id"] == json!(id) {
                assert!(m.get("error").is_none(), "{method} failed: {m}");
                return m["result"].clone();
            }
        }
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
