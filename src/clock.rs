//! Process CPU time, for the cost figures that runs report beside their wall time.

/// CPU time of this process, all threads, user + system \[s\], from `/proc/self/stat`
/// (Linux, 100 ticks per second); `None` where that file is missing or unreadable.
pub fn cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = &text[text.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ut: f64 = f.get(11)?.parse().ok()?;
    let st: f64 = f.get(12)?.parse().ok()?;
    Some((ut + st) / 100.0)
}
