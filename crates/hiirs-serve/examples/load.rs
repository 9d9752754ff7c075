//! A bounded load test of `hiirs serve` on loopback: starts the server binary on a free
//! port, sends 5,000 evaluation requests (the page's own request: a slider move with the
//! pinned design, spectra and impedance) from 32 concurrent clients on kept-alive
//! connections, and prints the errors, the p50/p99 latency, the throughput and the server's
//! peak resident memory (VmHWM). The server is stopped at the end. Exit 1 on any error.
//!
//! `cargo run --release -p hiirs-serve --example load -- [target/release/hiirs] [CLIENTS] [REQUESTS]`

#[path = "../tests/common/mod.rs"]
mod common;

use std::io::BufRead;
use std::net::SocketAddr;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let binary = args
        .get(1)
        .cloned()
        .unwrap_or_else(|| "target/release/hiirs".into());
    let clients: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(32);
    let requests: usize = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(5000);

    let mut server = Command::new(&binary)
        .args(["serve", "--port", "0"])
        .stdout(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| fail(&format!("cannot start {binary}: {e}")));
    let mut line = String::new();
    std::io::BufReader::new(server.stdout.take().expect("piped"))
        .read_line(&mut line)
        .unwrap_or_else(|e| fail(&format!("no URL from the server: {e}")));
    let addr: SocketAddr = line
        .trim()
        .rsplit("http://")
        .next()
        .and_then(|u| u.trim_end_matches('/').parse().ok())
        .unwrap_or_else(|| fail(&format!("no address in {line:?}")));

    let next = Arc::new(AtomicUsize::new(0));
    let errors = Arc::new(AtomicUsize::new(0));
    let start = Instant::now();
    let threads: Vec<_> = (0..clients)
        .map(|_| {
            let (next, errors) = (next.clone(), errors.clone());
            std::thread::spawn(move || client(addr, &next, &errors, requests))
        })
        .collect();
    let mut latencies: Vec<f64> = threads
        .into_iter()
        .flat_map(|t| t.join().unwrap_or_default())
        .collect();
    let elapsed = start.elapsed().as_secs_f64();
    let peak = peak_memory(server.id());
    let _ = server.kill();
    let _ = server.wait();

    latencies.sort_by(f64::total_cmp);
    let q = |p: f64| latencies[((latencies.len() as f64 - 1.0) * p).round() as usize];
    let errors = errors.load(Ordering::SeqCst);
    println!(
        "load: {} requests from {clients} clients in {elapsed:.2} s ({:.0} req/s), {errors} errors",
        latencies.len(),
        latencies.len() as f64 / elapsed
    );
    if !latencies.is_empty() {
        println!(
            "load: latency p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms",
            q(0.5),
            q(0.99),
            q(1.0)
        );
    }
    println!("load: server peak resident memory {peak}");
    if errors > 0 || latencies.len() != requests {
        std::process::exit(1);
    }
}

/// One client: takes request numbers until `requests` are taken; a different bore each
/// time, as a slider move.
fn client(addr: SocketAddr, next: &AtomicUsize, errors: &AtomicUsize, requests: usize) -> Vec<f64> {
    let mut out = Vec::new();
    let mut conn = match common::Connection::open(addr) {
        Ok(c) => c,
        Err(_) => {
            errors.fetch_add(1, Ordering::SeqCst);
            return out;
        }
    };
    loop {
        let n = next.fetch_add(1, Ordering::SeqCst);
        if n >= requests {
            return out;
        }
        let bore = 0.02 + 0.04 * (n % 1000) as f64 / 1000.0;
        let body = format!(
            r#"{{"current":{{"suspension":"hiirs","values":{{"hiirs.cylinder_bore":{bore}}}}},"pinned":{{"suspension":"hiirs","values":{{}}}}}}"#
        );
        let t = Instant::now();
        match conn.send("POST", "/api/evaluate", body.as_bytes()) {
            Ok(a) if a.status == 200 => out.push(t.elapsed().as_secs_f64() * 1e3),
            _ => {
                errors.fetch_add(1, Ordering::SeqCst);
                match common::Connection::open(addr) {
                    Ok(c) => conn = c,
                    Err(_) => return out,
                }
            }
        }
    }
}

/// VmHWM of a process (Linux), as text.
fn peak_memory(pid: u32) -> String {
    std::fs::read_to_string(format!("/proc/{pid}/status"))
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM"))
                .map(|l| l.split_whitespace().skip(1).collect::<Vec<_>>().join(" "))
        })
        .unwrap_or_else(|| "unknown (no /proc)".into())
}

fn fail(message: &str) -> ! {
    eprintln!("load: {message}");
    std::process::exit(2);
}
