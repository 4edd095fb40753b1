//! A minimal W3C WebDriver client over the std HTTP client of `common`, driving Debian's
//! chromedriver and headless chromium.
#![allow(dead_code)]
use super::http;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const ELEMENT: &str = "element-6066-11e4-a52e-4f735466cecf";

/// The browser binaries, or why they are missing.
pub fn find_browser() -> Result<(PathBuf, PathBuf), String> {
    let pick = |var: &str, default: &str| {
        std::env::var_os(var)
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from(default))
    };
    let chromium = pick("GLM_CHROMIUM", "/usr/bin/chromium");
    let driver = pick("GLM_CHROMEDRIVER", "/usr/bin/chromedriver");
    for p in [&chromium, &driver] {
        if !p.exists() {
            return Err(format!(
                "{} not found (install Debian's chromium and chromium-driver: apt-get install -y chromium chromium-driver; .ci/run does this)",
                p.display()
            ));
        }
    }
    Ok((chromium, driver))
}

/// A chromedriver child process and one browser session; both end on drop.
pub struct Browser {
    driver: Child,
    host: String,
    session: String,
}

impl Browser {
    /// Starts chromedriver and a headless chromium session with a fresh profile that
    /// downloads into `downloads`.
    pub fn start(
        chromium: &Path,
        chromedriver: &Path,
        profile: &Path,
        downloads: &Path,
    ) -> Browser {
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .port();
        let driver = Command::new(chromedriver)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("spawn chromedriver");
        let host = format!("127.0.0.1:{port}");
        let t0 = Instant::now();
        while std::net::TcpStream::connect(&host).is_err() {
            assert!(
                t0.elapsed() < Duration::from_secs(20),
                "chromedriver did not start"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
        let args = [
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-dev-shm-usage",
            "--window-size=1400,860",
            &format!("--user-data-dir={}", profile.display()),
        ];
        let caps = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {
                "binary": chromium.to_string_lossy(),
                "args": args,
                "prefs": {
                    "download.default_directory": downloads.to_string_lossy(),
                    "download.prompt_for_download": false,
                    "download.directory_upgrade": true,
                    "safebrowsing.enabled": false,
                },
            },
        }}});
        let (status, body) = http("POST", &host, "/session", Some(caps.to_string().as_bytes()));
        let v: Value = serde_json::from_slice(&body).unwrap();
        assert_eq!(status, 200, "new session: {v}");
        let session = v["value"]["sessionId"].as_str().unwrap().to_string();
        let b = Browser {
            driver,
            host,
            session,
        };
        // Allow downloads in headless mode explicitly, too.
        b.cmd(
            "POST",
            "goog/cdp/execute",
            json!({"cmd": "Browser.setDownloadBehavior",
                   "params": {"behavior": "allow", "downloadPath": downloads.to_string_lossy()}}),
        );
        b
    }

    /// One WebDriver command on the session; panics on a WebDriver error.
    pub fn cmd(&self, method: &str, path: &str, body: Value) -> Value {
        let url = format!("/session/{}/{path}", self.session);
        let payload = if method == "GET" {
            None
        } else {
            Some(body.to_string())
        };
        let (status, bytes) = http(
            method,
            &self.host,
            &url,
            payload.as_deref().map(str::as_bytes),
        );
        let v: Value = serde_json::from_slice(&bytes).unwrap_or(Value::Null);
        assert_eq!(status, 200, "{method} {path}: {v}");
        v["value"].clone()
    }

    pub fn goto(&self, url: &str) {
        self.cmd("POST", "url", json!({"url": url}));
    }

    /// Runs `script` (a function body; `arguments` holds `args`) and returns its value.
    pub fn js(&self, script: &str, args: Value) -> Value {
        self.cmd(
            "POST",
            "execute/sync",
            json!({"script": script, "args": args}),
        )
    }

    pub fn find(&self, css: &str) -> String {
        let v = self.cmd(
            "POST",
            "element",
            json!({"using": "css selector", "value": css}),
        );
        v[ELEMENT].as_str().unwrap().to_string()
    }

    pub fn click(&self, css: &str) {
        let e = self.find(css);
        self.cmd("POST", &format!("element/{e}/click"), json!({}));
    }

    pub fn type_into(&self, css: &str, text: &str) {
        let e = self.find(css);
        self.cmd("POST", &format!("element/{e}/clear"), json!({}));
        self.cmd("POST", &format!("element/{e}/value"), json!({"text": text}));
    }

    /// Performs W3C pointer actions (already built) with one mouse.
    pub fn mouse(&self, actions: Vec<Value>) {
        self.cmd(
            "POST",
            "actions",
            json!({"actions": [{"type": "pointer", "id": "mouse", "parameters": {"pointerType": "mouse"}, "actions": actions}]}),
        );
    }

    /// Presses and releases each key (WebDriver key values, e.g. "\u{E013}" for ↑).
    pub fn keys(&self, keys: &[&str]) {
        let mut a = Vec::new();
        for k in keys {
            a.push(json!({"type": "keyDown", "value": k}));
            a.push(json!({"type": "keyUp", "value": k}));
        }
        self.cmd(
            "POST",
            "actions",
            json!({"actions": [{"type": "key", "id": "kbd", "actions": a}]}),
        );
    }

    /// Polls `script` until it returns a truthy value (returned), or panics after `secs`.
    pub fn wait_for(&self, what: &str, script: &str, secs: u64) -> Value {
        let t0 = Instant::now();
        loop {
            let v = self.js(script, json!([]));
            let truthy =
                !matches!(&v, Value::Null | Value::Bool(false)) && v != json!("") && v != json!(0);
            if truthy {
                return v;
            }
            assert!(
                t0.elapsed() < Duration::from_secs(secs),
                "timed out waiting for {what}"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// The page as PNG bytes.
    pub fn screenshot(&self) -> Vec<u8> {
        let v = self.cmd("GET", "screenshot", Value::Null);
        base64_decode(v.as_str().unwrap())
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = http(
            "DELETE",
            &self.host,
            &format!("/session/{}", self.session),
            None,
        );
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

/// Mouse: move to a viewport point.
pub fn move_to(x: f64, y: f64, ms: u64) -> Value {
    json!({"type": "pointerMove", "duration": ms, "origin": "viewport", "x": x.round() as i64, "y": y.round() as i64})
}

/// Mouse: press or release a button (0 primary, 1 middle, 2 secondary).
pub fn button(down: bool, b: u8) -> Value {
    json!({"type": if down { "pointerDown" } else { "pointerUp" }, "button": b})
}

fn base64_decode(s: &str) -> Vec<u8> {
    let val = |c: u8| match c {
        b'A'..=b'Z' => Some(c - b'A'),
        b'a'..=b'z' => Some(c - b'a' + 26),
        b'0'..=b'9' => Some(c - b'0' + 52),
        b'+' => Some(62),
        b'/' => Some(63),
        _ => None,
    };
    let mut out = Vec::with_capacity(s.len() * 3 / 4);
    let (mut acc, mut bits) = (0u32, 0);
    for v in s.bytes().filter_map(val) {
        acc = (acc << 6) | v as u32;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    out
}
