//! Input mutators shared by the bounded fuzz test (`tests/fuzz_inputs.rs`) and
//! the long harness (`examples/fuzz_inputs.rs`): scene text, `--set` values,
//! URDF text and PNG bytes, each mutated from a shipped or generated original
//! by a seeded generator, so every case is reproducible from its seed.
#![allow(dead_code)]

/// SplitMix64: a tiny seeded generator (no dependency; the same everywhere).
pub struct Gen(u64);

impl Gen {
    /// A generator for case `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed ^ 0x9e37_79b9_7f4a_7c15)
    }

    /// The next 64 random bits.
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        ((self.next() >> 11) as f64 / (1u64 << 53) as f64) < p
    }

    /// One element of `items`.
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// TOML values that broke, or might break, a parser or a validator.
pub const NASTY_TOML: &[&str] = &[
    "nan",
    "+inf",
    "-inf",
    "1e308",
    "-1e308",
    "5e-324",
    "0",
    "0.0",
    "-0.0",
    "-1",
    "1",
    "2",
    "1e30",
    "1e-30",
    "18446744073709551615",
    "9223372036854775807",
    "-9223372036854775808",
    "4096",
    "4097",
    "65536",
    "0.5",
    "\"x\"",
    "\"\"",
    "true",
    "false",
    "[]",
    "[0.5]",
    "[0.5, 0.6]",
    "[0.5, 0.6, 0.7, \"x\"]",
    "[64, 64]",
    "[0.0, 0.0, 1.0]",
    "{}",
    "{cube = 1.0}",
    "{cube = 1e308, triangle = 1e308}",
    "{cube = 5e-324}",
    "{cube = 0.0}",
    "{a = 1}",
    "1979-05-27T07:32:00Z",
    "'''x'''",
];

/// A random TOML value: a nasty one, or a random number.
pub fn toml_value(g: &mut Gen) -> String {
    match g.below(4) {
        0 => format!("{:?}", f64::from_bits(g.next())).replace("NaN", "nan"),
        1 => format!("{}", g.next() as i64 >> g.below(64)),
        2 => format!("{:.6}", (g.next() % 20_000) as f64 / 100.0 - 50.0),
        _ => g.pick(NASTY_TOML).to_string(),
    }
}

/// Every leaf key of the scene schema with its default value.
pub fn scene_defaults() -> Vec<(String, toml::Value)> {
    fn walk(t: &toml::Table, prefix: &str, out: &mut Vec<(String, toml::Value)>) {
        for (k, v) in t {
            let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
            match v {
                toml::Value::Table(sub) => walk(sub, &key, out),
                _ => out.push((key, v.clone())),
            }
        }
    }
    let mut out = Vec::new();
    walk(&preshape::scene::schema_table(), "", &mut out);
    out
}

/// A value of the same type as `v`, near it or scaled (the plausible-but-odd inputs).
pub fn perturb(g: &mut Gen, v: &toml::Value) -> toml::Value {
    use toml::Value;
    match v {
        Value::Float(f) => {
            let k = *g.pick(&[0.0, 0.5, 0.9, 0.99, 1.01, 1.1, 1.5, 2.0, 3.0, 10.0, -1.0, 1e-3, 1e3]);
            Value::Float(if *f == 0.0 { k * 0.1 } else { f * k })
        }
        Value::Integer(i) => {
            let k = *g.pick(&[0i64, 1, 1, 2, 3, 10]);
            Value::Integer(i.saturating_mul(k).saturating_add(*g.pick(&[-1i64, 0, 0, 1])))
        }
        Value::Boolean(b) => Value::Boolean(!b),
        Value::Array(a) => Value::Array(a.iter().map(|x| perturb(g, x)).collect()),
        other => other.clone(),
    }
}

/// Every dotted key of the scene schema (sections too), e.g. `render.width`, `objects.mix`.
pub fn scene_keys() -> Vec<String> {
    fn walk(t: &toml::Table, prefix: &str, out: &mut Vec<String>) {
        for (k, v) in t {
            let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
            out.push(key.clone());
            if let toml::Value::Table(sub) = v {
                walk(sub, &key, out);
            }
        }
    }
    let mut keys = Vec::new();
    walk(&preshape::scene::schema_table(), "", &mut keys);
    keys
}

fn char_floor(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// A mutated scene text: one to three edits of a shipped scene (or of an empty one).
pub fn scene_text(g: &mut Gen, keys: &[String]) -> String {
    if g.chance(0.4) {
        // Plausible: one to three keys set to odd values of the right type (the rest default).
        let defaults = scene_defaults();
        let mut sections: std::collections::BTreeMap<String, Vec<String>> = Default::default();
        for _ in 0..1 + g.below(3) {
            let (key, v) = g.pick(&defaults).clone();
            let (section, leaf) = key.rsplit_once('.').unwrap_or(("", &key));
            let line = format!("{leaf} = {}", perturb(g, &v));
            let lines = sections.entry(section.to_string()).or_default();
            if !lines.iter().any(|l| l.split(" = ").next() == Some(leaf)) {
                lines.push(line);
            }
        }
        let mut text = String::new();
        for (section, lines) in sections {
            if !section.is_empty() {
                text.push_str(&format!("[{section}]\n"));
            }
            for l in lines {
                text.push_str(&l);
                text.push('\n');
            }
        }
        return text;
    }
    let originals =
        [preshape::scene::DEFAULT_SCENE, include_str!("../../scenes/piater2001.toml"), "name = \"bare\"\n", ""];
    let mut lines: Vec<String> = g.pick(&originals).lines().map(str::to_string).collect();
    for _ in 0..1 + g.below(3) {
        let n = lines.len();
        match g.below(8) {
            // A value replaced.
            0 | 1 if n > 0 => {
                let i = g.below(n);
                if let Some(eq) = lines[i].find('=') {
                    lines[i] = format!("{}= {}", &lines[i][..eq], toml_value(g));
                }
            }
            // A key inserted, dotted from the top or under its section header.
            2 | 3 => {
                let key = g.pick(keys).clone();
                let line = match key.rsplit_once('.') {
                    Some((section, leaf)) if g.chance(0.5) => format!("[{section}]\n{leaf} = {}", toml_value(g)),
                    _ => format!("{key} = {}", toml_value(g)),
                };
                let at = if n == 0 { 0 } else { g.below(n + 1) };
                lines.insert(at, line);
            }
            4 if n > 0 => {
                lines.remove(g.below(n));
            }
            5 if n > 0 => {
                let i = g.below(n);
                let l = lines[i].clone();
                lines.insert(i, l);
            }
            6 if n > 0 => {
                let i = g.below(n);
                let at = char_floor(&lines[i], g.below(lines[i].len() + 1));
                let c = *g.pick(&['[', ']', '=', '"', '{', '}', ',', '.', '#', 'x', '0', '\\', ' ']);
                lines[i].insert(at, c);
            }
            _ => {
                let text = lines.join("\n");
                let cut = char_floor(&text, g.below(text.len() + 1));
                lines = text[..cut].lines().map(str::to_string).collect();
            }
        }
    }
    lines.join("\n") + "\n"
}

/// One to three `--set` assignments: schema keys (or near misses) with random values.
pub fn set_values(g: &mut Gen, keys: &[String]) -> Vec<String> {
    if g.chance(0.5) {
        let defaults = scene_defaults();
        return (0..1 + g.below(2))
            .map(|_| {
                let (key, v) = g.pick(&defaults).clone();
                format!("{key}={}", perturb(g, &v))
            })
            .collect();
    }
    (0..1 + g.below(3))
        .map(|_| {
            let mut key = g.pick(keys).clone();
            match g.below(12) {
                0 => key.push('x'),
                1 => key = format!("{key}.sub"),
                2 => key = key.replace('.', ".."),
                3 => return key, // no `=`
                _ => {}
            }
            format!("{key}={}", toml_value(g))
        })
        .collect()
}

/// Values of URDF attributes that broke, or might break, the loader or the physics.
pub const NASTY_URDF: &[&str] = &[
    "NaN",
    "nan",
    "inf",
    "-inf",
    "1e300",
    "-1e300",
    "1e30",
    "-1e30",
    "0",
    "-0",
    "-1",
    "5e-324",
    "1e-30",
    "",
    " ",
    "x",
    "0 0",
    "0 0 0",
    "0 0 0 0",
    "NaN 0 1",
    "inf 0 0",
    "1e300 0 0",
    "0 0 1e30",
    "-1 -1 -1",
    "1 1 1",
    "0.001 0.001 0.001",
    "3.14159",
    "100",
    "1e6",
    "package://x/y.stl",
    "none.stl",
    "revolute",
    "fixed",
    "prismatic",
    "continuous",
    "floating",
    "palm",
    "f0_tip",
    "f1_knuckle",
];

/// Byte ranges of every attribute value (`name="…"`) in `text`.
fn attribute_values(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i + 1 < b.len() {
        if b[i] == b'=' && b[i + 1] == b'"' {
            let start = i + 2;
            if let Some(len) = text[start..].find('"') {
                out.push((start, start + len));
                i = start + len;
            }
        }
        i += 1;
    }
    out
}

/// A mutated URDF text: one to three edits of the shipped hand.
pub fn urdf_text(g: &mut Gen) -> String {
    let mut text = preshape::hand::model::DEFAULT_URDF.to_string();
    if g.chance(0.5) {
        // Plausible: the numbers of one or two attributes scaled or nudged.
        let factor = *g.pick(&[0.0, 0.5, 0.9, 0.99, 1.01, 1.1, 1.5, 2.0, 10.0, -1.0, 1e-3, 1e3]);
        for _ in 0..1 + g.below(2) {
            let spans = attribute_values(&text);
            let numeric: Vec<(usize, usize)> = spans
                .into_iter()
                .filter(|&(a, b)| {
                    let v = &text[a..b];
                    !v.trim().is_empty() && v.split_whitespace().all(|x| x.parse::<f64>().is_ok())
                })
                .collect();
            let (a, b) = numeric[g.below(numeric.len())];
            let scaled: Vec<String> = text[a..b]
                .split_whitespace()
                .map(|x| {
                    let x: f64 = x.parse().unwrap_or(0.0);
                    let y = if x == 0.0 && g.chance(0.3) { 0.01 * factor } else { x * factor };
                    format!("{y}")
                })
                .collect();
            text.replace_range(a..b, &scaled.join(" "));
        }
        return text;
    }
    for _ in 0..1 + g.below(3) {
        match g.below(10) {
            // An attribute value replaced (the most common way a model is wrong).
            0..=4 => {
                let spans = attribute_values(&text);
                let (a, b) = spans[g.below(spans.len())];
                let v = if g.chance(0.3) {
                    format!("{:e}", f64::from_bits(g.next()))
                } else {
                    g.pick(NASTY_URDF).to_string()
                };
                text.replace_range(a..b, &v);
            }
            // A whole element (line) dropped or duplicated.
            5 | 6 => {
                let lines: Vec<&str> = text.lines().collect();
                let i = g.below(lines.len());
                let mut out: Vec<&str> = lines.clone();
                if g.chance(0.5) {
                    out.remove(i);
                } else {
                    out.insert(i, lines[i]);
                }
                text = out.join("\n");
            }
            // A link block duplicated (same name, or renamed).
            7 => {
                let starts: Vec<usize> = text.match_indices("<link name=").map(|(i, _)| i).collect();
                if !starts.is_empty() {
                    let s = starts[g.below(starts.len())];
                    if let Some(len) = text[s..].find("</link>") {
                        let block = text[s..s + len + 7].to_string();
                        let block = if g.chance(0.5) { block.replacen("name=\"", "name=\"copy_", 1) } else { block };
                        let at = text.rfind("</robot>").unwrap_or(text.len());
                        text.insert_str(at, &block);
                    }
                }
            }
            // Deep nesting, many elements or a second root.
            8 => {
                let at = text.rfind("</robot>").unwrap_or(text.len());
                let extra = match g.below(3) {
                    0 => {
                        let d = 1 + g.below(40);
                        format!("{}{}", "<a>".repeat(d), "</a>".repeat(d))
                    }
                    1 => (0..g.below(200)).map(|i| format!("<link name=\"n{i}\"/>")).collect(),
                    _ => "</robot><robot name=\"two\">".to_string(),
                };
                text.insert_str(at, &extra);
            }
            // Truncated.
            _ => {
                let cut = char_floor(&text, g.below(text.len() + 1));
                text.truncate(cut);
            }
        }
    }
    text
}

/// PNG bytes: a small generated image, its header or data damaged.
pub fn png_bytes(g: &mut Gen) -> Vec<u8> {
    let (w, h) = (1 + g.below(96) as u32, 1 + g.below(96) as u32);
    let seed = g.next();
    let img =
        image::GrayImage::from_fn(w, h, |x, y| image::Luma([((x as u64 * 31 + y as u64 * 17 + seed) % 251) as u8]));
    let mut bytes = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png).unwrap();
    match g.below(6) {
        // IHDR width/height (bytes 16..24) set to something else, CRC left stale or not.
        0 | 1 => {
            let v = *g.pick(&[0u32, 1, 4000, 65_535, 1 << 20, u32::MAX, 0x7fff_ffff]);
            let at = 16 + 4 * g.below(2);
            bytes[at..at + 4].copy_from_slice(&v.to_be_bytes());
        }
        // Random bytes flipped.
        2 | 3 => {
            for _ in 0..1 + g.below(8) {
                let i = g.below(bytes.len());
                bytes[i] ^= 1 << g.below(8);
            }
        }
        4 => bytes.truncate(g.below(bytes.len())),
        _ => bytes.extend((0..g.below(64)).map(|_| g.next() as u8)),
    }
    bytes
}
