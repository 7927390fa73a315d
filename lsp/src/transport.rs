//! The base protocol over a byte stream: `Content-Length` frames of
//! JSON-RPC messages, read by a thread that never gives up on a client.
//!
//! `lsp-server`'s own reader ends the connection at the first malformed
//! frame and allocates whatever length a header claims. This one answers
//! what it cannot read and goes on, as JSON-RPC asks:
//! - a body that is not JSON (or not UTF-8) is answered `-32700`
//!   (ParseError), one that is JSON but not a message (a batch array, an
//!   object without `method` or `id`) `-32600` (InvalidRequest), each
//!   with a `null` id;
//! - header lines may end in CRLF or LF; a block without a numeric
//!   `Content-Length` is answered `-32700` and the reader looks for the
//!   next `Content-Length` header, wherever in a line it starts, so it
//!   finds the next frame after a body it could not delimit;
//! - a frame longer than [`MAX_FRAME_BYTES`] is answered `-32700` and
//!   skipped without being held (its bytes are read and dropped, up to
//!   [`MAX_SKIPPED_BYTES`]; a length past that is treated as a header
//!   without a length), and a header line longer than [`MAX_HEADER_LINE`]
//!   is dropped the same way.

use crossbeam_channel::{Receiver, Sender};
use lsp_server::Message;
use serde_json::{json, Value};
use std::io::{BufRead, Read, Write};

/// The largest frame read: four times the largest document the server
/// analyzes (JSON escapes can make a text longer), plus room for the
/// rest of the message.
pub const MAX_FRAME_BYTES: usize = 4 * crate::server::MAX_DOCUMENT_BYTES + (1 << 20);

/// The most bytes of an over-long frame the reader skips; a larger length
/// is taken as garbage.
pub const MAX_SKIPPED_BYTES: u64 = 1 << 30;

/// The longest header line kept (longer ones are read and dropped).
pub const MAX_HEADER_LINE: usize = 8 << 10;

/// JSON-RPC's codes for messages that cannot be read.
const PARSE_ERROR: i32 = -32700;
const INVALID_REQUEST: i32 = -32600;

/// A connection over stdin and stdout, with the threads that serve it.
pub fn stdio() -> (lsp_server::Connection, IoThreads) {
    let (to_client, outgoing) = crossbeam_channel::unbounded::<Message>();
    let (incoming, from_client) = crossbeam_channel::unbounded::<Message>();
    let (errors, answers) = crossbeam_channel::unbounded::<Value>();
    let reader = std::thread::spawn(move || {
        let stdin = std::io::stdin();
        read_frames(stdin.lock(), &incoming, &errors);
    });
    let writer = std::thread::spawn(move || {
        let stdout = std::io::stdout();
        write_frames(stdout.lock(), &outgoing, &answers);
    });
    (
        lsp_server::Connection {
            sender: to_client,
            receiver: from_client,
        },
        IoThreads { reader, writer },
    )
}

/// The reader and writer of [`stdio`].
pub struct IoThreads {
    reader: std::thread::JoinHandle<()>,
    writer: std::thread::JoinHandle<()>,
}

impl IoThreads {
    /// Waits for the writer to send what was queued. The reader is left
    /// blocked on stdin: the process exits without it.
    pub fn join(self) -> Result<(), String> {
        drop(self.reader);
        self.writer
            .join()
            .map_err(|_| "the language server's writer thread panicked".to_string())
    }
}

/// Writes the server's messages and the reader's answers as frames,
/// until the server's channel closes or the client hangs up.
pub fn write_frames(mut out: impl Write, messages: &Receiver<Message>, answers: &Receiver<Value>) {
    let never = crossbeam_channel::never();
    let mut answers = answers;
    loop {
        let body = crossbeam_channel::select! {
            recv(messages) -> m => match m {
                Ok(m) => serde_json::to_vec(&m),
                Err(_) => return,
            },
            recv(answers) -> v => match v {
                Ok(v) => serde_json::to_vec(&v),
                // The reader ended; the server's messages go on.
                Err(_) => {
                    answers = &never;
                    continue;
                }
            },
        };
        let Ok(body) = body else { continue };
        let sent = write!(out, "Content-Length: {}\r\n\r\n", body.len())
            .and_then(|_| out.write_all(&body))
            .and_then(|_| out.flush());
        if sent.is_err() {
            return;
        }
    }
}

/// What one header block said.
enum Header {
    /// `Content-Length: n`.
    Length(usize),
    /// A block without a usable length (missing, not a number, past
    /// [`MAX_SKIPPED_BYTES`]); why.
    Unusable(String),
    /// A frame longer than [`MAX_FRAME_BYTES`], skipped.
    Skipped(u64),
    /// The end of the stream.
    End,
}

/// Reads frames from `input` until it ends: messages go to `incoming`,
/// the answers to unreadable ones (JSON-RPC error responses) to `errors`.
pub fn read_frames(mut input: impl BufRead, incoming: &Sender<Message>, errors: &Sender<Value>) {
    // JSON-RPC: the id of a request that could not be read is null.
    let reply = |id: Value, code: i32, message: String| {
        let _ = errors.send(json!({
            "jsonrpc": "2.0",
            "id": id,
            "error": { "code": code, "message": message },
        }));
    };
    let answer = |code: i32, message: String| reply(Value::Null, code, message);
    loop {
        let len = match read_header(&mut input) {
            Header::End => return,
            Header::Length(n) => n,
            Header::Unusable(why) => {
                answer(PARSE_ERROR, why);
                continue;
            }
            Header::Skipped(n) => {
                answer(
                    PARSE_ERROR,
                    format!("a frame of {n} bytes is longer than the {MAX_FRAME_BYTES} the server reads; skipped"),
                );
                continue;
            }
        };
        let mut body = vec![0; len];
        if input.read_exact(&mut body).is_err() {
            return;
        }
        let value: Value = match serde_json::from_slice(&body) {
            Ok(v) => v,
            Err(e) => {
                answer(PARSE_ERROR, format!("the message is not JSON: {e}"));
                continue;
            }
        };
        if value.is_array() {
            answer(
                INVALID_REQUEST,
                "batches of messages are not part of the Language Server Protocol".into(),
            );
            continue;
        }
        let id = value.get("id").cloned();
        match serde_json::from_value::<Message>(value) {
            Ok(m) => {
                if incoming.send(m).is_err() {
                    return;
                }
            }
            Err(e) => {
                let message = format!("not a JSON-RPC request, response or notification: {e}");
                let id = id.filter(|id| id.is_number() || id.is_string());
                reply(id.unwrap_or(Value::Null), INVALID_REQUEST, message);
            }
        }
    }
}

/// Reads one header block (to its empty line).
fn read_header(input: &mut impl BufRead) -> Header {
    let mut length: Option<Result<u64, String>> = None;
    let mut any = false;
    loop {
        let Some(line) = read_line(input) else {
            return Header::End;
        };
        let line = line.trim_end_matches(['\r', '\n']);
        if line.is_empty() {
            if !any {
                // Blank lines between frames.
                continue;
            }
            break;
        }
        any = true;
        // The header may start anywhere in a line: after a body the
        // reader could not delimit, the next frame's header follows it.
        let lower = line.to_ascii_lowercase();
        if let Some(at) = lower.rfind("content-length:") {
            let value = line[at + "content-length:".len()..].trim();
            length = Some(
                value
                    .parse::<u64>()
                    .map_err(|_| format!("`Content-Length: {value}` is not a length")),
            );
        }
    }
    match length {
        None => Header::Unusable("a header without `Content-Length`".into()),
        Some(Err(why)) => Header::Unusable(why),
        Some(Ok(n)) if n as u128 > MAX_FRAME_BYTES as u128 => {
            if n > MAX_SKIPPED_BYTES {
                return Header::Unusable(format!(
                    "`Content-Length: {n}` is past any frame the server reads"
                ));
            }
            match std::io::copy(&mut input.take(n), &mut std::io::sink()) {
                Ok(read) if read == n => Header::Skipped(n),
                Ok(_) | Err(_) => Header::End,
            }
        }
        Some(Ok(n)) => Header::Length(n as usize),
    }
}

/// One line of at most [`MAX_HEADER_LINE`] bytes (the rest of a longer
/// one is read and dropped), lossily decoded; `None` at the end.
fn read_line(input: &mut impl BufRead) -> Option<String> {
    let mut line = Vec::new();
    let mut ended = false;
    loop {
        let buf = match input.fill_buf() {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(_) => return None,
        };
        if buf.is_empty() {
            return (!line.is_empty() || ended)
                .then(|| String::from_utf8_lossy(&line).into_owned());
        }
        let (take, newline) = match buf.iter().position(|b| *b == b'\n') {
            Some(i) => (i + 1, true),
            None => (buf.len(), false),
        };
        let room = MAX_HEADER_LINE.saturating_sub(line.len());
        line.extend_from_slice(&buf[..take.min(room)]);
        input.consume(take);
        ended = true;
        if newline {
            return Some(String::from_utf8_lossy(&line).into_owned());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The messages and error answers `input` reads as.
    fn read(input: &[u8]) -> (Vec<Message>, Vec<Value>) {
        let (tx, rx) = crossbeam_channel::unbounded();
        let (etx, erx) = crossbeam_channel::unbounded();
        read_frames(input, &tx, &etx);
        drop((tx, etx));
        (rx.iter().collect(), erx.iter().collect())
    }

    fn frame(body: &str) -> String {
        format!("Content-Length: {}\r\n\r\n{body}", body.len())
    }

    const PING: &str = r#"{"jsonrpc":"2.0","id":7,"method":"shutdown"}"#;

    #[test]
    fn good_frames_pass_in_both_line_endings() {
        let lf = format!("Content-Length: {}\n\n{PING}", PING.len());
        let input = format!("{}{lf}", frame(PING));
        let (messages, errors) = read(input.as_bytes());
        assert_eq!(messages.len(), 2);
        assert!(errors.is_empty(), "{errors:?}");
    }

    #[test]
    fn every_bad_frame_is_answered_and_the_next_one_read() {
        let cases: Vec<(String, i64, &str)> = vec![
            (frame("{not json"), PARSE_ERROR as i64, "not JSON"),
            (
                "Content-Length: 3\r\n\r\n\u{ff}\u{fe}x".to_string(),
                PARSE_ERROR as i64,
                "not JSON",
            ),
            (frame("[1, 2]"), INVALID_REQUEST as i64, "batches"),
            (
                frame(r#"{"jsonrpc":"2.0"}"#),
                INVALID_REQUEST as i64,
                "not a JSON-RPC",
            ),
            (
                "Content-Length: many\r\n\r\n".into(),
                PARSE_ERROR as i64,
                "not a length",
            ),
            (
                "Content-Length: 18446744073709551616\r\n\r\n".into(),
                PARSE_ERROR as i64,
                "not a length",
            ),
            (
                "Content-Length: 18446744073709551615\r\n\r\n".into(),
                PARSE_ERROR as i64,
                "past any frame",
            ),
            (
                "Content-Length: 99999999999\r\n\r\n".into(),
                PARSE_ERROR as i64,
                "past any frame",
            ),
            // No length: the body is read as header lines, and the next
            // frame's header, glued to it, is found.
            (
                format!("Content-Type: x\r\n\r\n{PING}"),
                PARSE_ERROR as i64,
                "without",
            ),
        ];
        for (bad, code, says) in cases {
            let input = format!("{bad}{}", frame(PING));
            let (messages, errors) = read(input.as_bytes());
            assert_eq!(messages.len(), 1, "{bad:?}: {messages:?} {errors:?}");
            assert_eq!(errors.len(), 1, "{bad:?}: {errors:?}");
            assert_eq!(errors[0]["error"]["code"], json!(code), "{bad:?}");
            assert_eq!(errors[0]["id"], Value::Null, "{bad:?}");
            let message = errors[0]["error"]["message"].as_str().unwrap();
            assert!(message.contains(says), "{bad:?}: {message}");
        }
    }

    #[test]
    fn an_invalid_message_with_an_id_is_answered_with_it() {
        let (_, errors) = read(frame(r#"{"jsonrpc":"2.0","id":5,"params":1}"#).as_bytes());
        assert_eq!(errors[0]["id"], json!(5), "{errors:?}");
    }

    #[test]
    fn frames_past_the_limit_are_skipped_without_being_held() {
        let n = MAX_FRAME_BYTES + 1;
        let mut input = format!("Content-Length: {n}\r\n\r\n").into_bytes();
        input.resize(input.len() + n, b' ');
        input.extend_from_slice(frame(PING).as_bytes());
        let (messages, errors) = read(&input);
        assert_eq!(messages.len(), 1);
        assert!(errors[0]["error"]["message"]
            .as_str()
            .unwrap()
            .contains("skipped"));
        // A frame at the limit is read.
        let body = format!(
            r#"{{"jsonrpc":"2.0","method":"x","params":"{}"}}"#,
            "a".repeat(MAX_FRAME_BYTES - 64)
        );
        let (messages, errors) = read(frame(&body).as_bytes());
        assert!(body.len() <= MAX_FRAME_BYTES);
        assert_eq!((messages.len(), errors.len()), (1, 0));
    }

    #[test]
    fn long_header_lines_are_dropped() {
        let input = format!("X-Junk: {}\r\n{}", "j".repeat(1 << 20), frame(PING));
        let (messages, errors) = read(input.as_bytes());
        assert_eq!((messages.len(), errors.len()), (1, 0));
    }
}
