//! `cargo xtask serve`'s web server: the web build's static files on http://127.0.0.1:8080,
//! with the content types a browser needs (`application/wasm` for streaming compilation).
//! Only what a local preview needs: GET and HEAD, one thread per connection, no caching.

use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Component, Path, PathBuf};

use crate::Result;

/// Where `cargo xtask serve` listens.
pub const ADDRESS: &str = "127.0.0.1:8080";

/// Serves the files under `root` until the process is stopped.
pub fn serve(root: &str) -> Result {
    let listener = TcpListener::bind(ADDRESS).map_err(|e| {
        format!("cannot listen on {ADDRESS}: {e} (is another server using the port?)")
    })?;
    eprintln!("xtask: serving {root}/ on http://{ADDRESS}/ (Ctrl-C stops it)");
    for stream in listener.incoming().flatten() {
        let root = PathBuf::from(root);
        std::thread::spawn(move || {
            // A browser that hangs up mid-answer is not the server's failure.
            let _ = answer(stream, &root);
        });
    }
    Ok(())
}

/// Reads one request from `stream` and answers it with the file it names, 404 or 405.
fn answer(mut stream: TcpStream, root: &Path) -> std::io::Result<()> {
    let mut request_line = String::new();
    let mut reader = BufReader::new(stream.try_clone()?);
    reader.read_line(&mut request_line)?;
    // Drain the headers; nothing in them changes the answer.
    let mut header = String::new();
    while reader.read_line(&mut header)? > 2 {
        header.clear();
    }
    let mut words = request_line.split_whitespace();
    let (method, target) = (words.next().unwrap_or(""), words.next().unwrap_or("/"));
    if method != "GET" && method != "HEAD" {
        return reply(
            &mut stream,
            "405 Method Not Allowed",
            "text/plain",
            b"",
            true,
        );
    }
    let file = match file_for(root, target) {
        Some(file) => file,
        None => return reply(&mut stream, "404 Not Found", "text/plain", b"", true),
    };
    match std::fs::read(&file) {
        Ok(body) => reply(
            &mut stream,
            "200 OK",
            content_type(&file),
            &body,
            method == "GET",
        ),
        Err(_) => reply(&mut stream, "404 Not Found", "text/plain", b"", true),
    }
}

/// The file a request's target names under `root` (`/` is `index.html`), or `None` for a
/// target that would leave `root` or is not a plain path.
fn file_for(root: &Path, target: &str) -> Option<PathBuf> {
    let path = target.split(['?', '#']).next().unwrap_or("/");
    let relative = Path::new(path.trim_start_matches('/'));
    if !relative
        .components()
        .all(|c| matches!(c, Component::Normal(_)))
    {
        return None;
    }
    let file = root.join(relative);
    Some(if file.is_dir() {
        file.join("index.html")
    } else {
        file
    })
}

/// The content type of `file` by its extension.
fn content_type(file: &Path) -> &'static str {
    match file.extension().and_then(|e| e.to_str()) {
        Some("html") => "text/html; charset=utf-8",
        Some("js" | "mjs") => "text/javascript",
        Some("wasm") => "application/wasm",
        Some("json") => "application/json",
        Some("css") => "text/css",
        Some("svg") => "image/svg+xml",
        Some("png") => "image/png",
        Some("ts") => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    }
}

fn reply(
    stream: &mut TcpStream,
    status: &str,
    content_type: &str,
    body: &[u8],
    with_body: bool,
) -> std::io::Result<()> {
    write!(
        stream,
        "HTTP/1.1 {status}\r\nContent-Type: {content_type}\r\nContent-Length: {}\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n",
        body.len()
    )?;
    if with_body {
        stream.write_all(body)?;
    }
    stream.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_target_names_a_file_under_the_root_and_never_one_outside_it() {
        let root = Path::new("dist");
        assert_eq!(file_for(root, "/highs.js?v=1"), Some(root.join("highs.js")));
        assert_eq!(
            file_for(root, "/examples/embed.html"),
            Some(root.join("examples/embed.html"))
        );
        assert_eq!(file_for(root, "/../Cargo.toml"), None);
        assert_eq!(file_for(root, "/examples/../../secret"), None);
        assert_eq!(content_type(Path::new("a_bg.wasm")), "application/wasm");
    }
}
