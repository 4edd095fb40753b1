//! The report files of a benchmark run (report.md, report.html), generated sections of
//! hand-written pages, and atomic writing of every output file.
use super::table::escape;
use super::tables::{
    ablation_table, table_3_1_over, table_5_3_with, table_5_4_over, targets_table_over,
};
use super::thesis::{thesis_table_3_1, thesis_table_5_3};
use crate::Results;

/// How the short-wall columns of table 5.3 are counted (crate `seeds` module docs).
const SHORT_WALL_NOTE: &str = "\nShort walls (≤ 25 cm): a scan *sees* one when ≥ 5 \
    case-C readings hit it (SPEC §4's 20 cm span cannot be met by a 20 cm wall); it is \
    *determined* when the TLS line of those readings alone corresponds to the wall under \
    SPEC §4's rule (abs Δα ≤ 5°, abs Δr ≤ 10 cm, overlap ≥ 50 %). Counts are summed over \
    every seed of the run; the per-wall errors are of the first seed.\n";

/// "seed N" or "seeds A, B, … (mean ± sd over them)".
fn seeds_text(o: &crate::OverSeeds) -> String {
    match o.seeds.as_slice() {
        [s] => format!("seed {s}"),
        s => format!(
            "seeds {} (tables 5.4 and 3.1: mean ± sd over them; table 5.3 and the \
             figures: seed {})",
            s.iter().map(u64::to_string).collect::<Vec<_>>().join(", "),
            s.first().copied().unwrap_or(0)
        ),
    }
}

/// Why [`replace_marked`] refused a document.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MarkerError {
    /// A marker line is missing, repeated, or the end comes before the begin.
    #[error("expected one line `{begin}` followed later by one line `{end}`")]
    Markers {
        /// The begin marker looked for.
        begin: String,
        /// The end marker looked for.
        end: String,
    },
}

/// Replaces what lies between the lines `<!-- glm-eval:NAME:begin -->` and
/// `<!-- glm-eval:NAME:end -->` of a Markdown document with `body` (markers kept), so
/// a hand-written page (e.g. docs/algorithms.md) can hold a generated table.
///
/// ```
/// use glm_eval::report::replace_marked;
/// let doc = "intro\n<!-- glm-eval:t:begin -->\nold\n<!-- glm-eval:t:end -->\nend\n";
/// let new = replace_marked(doc, "t", "new\n").unwrap();
/// assert_eq!(new, "intro\n<!-- glm-eval:t:begin -->\nnew\n<!-- glm-eval:t:end -->\nend\n");
/// assert!(replace_marked("no markers", "t", "x").is_err());
/// ```
pub fn replace_marked(doc: &str, name: &str, body: &str) -> Result<String, MarkerError> {
    let begin = format!("<!-- glm-eval:{name}:begin -->");
    let end = format!("<!-- glm-eval:{name}:end -->");
    let err = || MarkerError::Markers {
        begin: begin.clone(),
        end: end.clone(),
    };
    let find_line = |m: &str| -> Result<(usize, usize), MarkerError> {
        let mut found = None;
        let mut at = 0;
        for line in doc.split_inclusive('\n') {
            if line.trim_end() == m {
                if found.is_some() {
                    return Err(err());
                }
                found = Some((at, at + line.len()));
            }
            at += line.len();
        }
        found.ok_or_else(err)
    };
    let (_, b_end) = find_line(&begin)?;
    let (e_start, _) = find_line(&end)?;
    if e_start < b_end {
        return Err(err());
    }
    let mut out = String::with_capacity(doc.len() + body.len());
    out.push_str(&doc[..b_end]);
    out.push_str(body);
    if !body.is_empty() && !body.ends_with('\n') {
        out.push('\n');
    }
    out.push_str(&doc[e_start..]);
    Ok(out)
}

/// A figure of the report: file name (relative to the report) and SVG text.
///
/// ```
/// let f = glm_eval::report::Figure { file: "eval-x.svg".into(), caption: "x".into(), svg: "<svg/>".into() };
/// assert_eq!(f.file, "eval-x.svg");
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File name, e.g. `eval-fig53.svg`.
    pub file: String,
    /// Caption (plain text).
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

/// Facts about a run that the report states besides the results.
///
/// ```
/// let m = glm_eval::report::RunInfo::default();
/// assert_eq!(m.threads, 0);
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunInfo {
    /// The command that produced the report.
    pub command: String,
    /// Worker threads used (timings were taken with that many extractors running at
    /// once).
    pub threads: usize,
    /// Wall-clock time of the whole run (s).
    pub run_seconds: f64,
    /// A note on the machine (cores, load) printed with the timing remark.
    pub machine: String,
    /// Extra Markdown sections (e.g. the parameters of every method), appended in order.
    pub sections: Vec<(String, String)>,
    /// The run over several seeds, when it was one: tables 5.4, 3.1 and the targets
    /// show its means ± sd, table 5.3 its short walls (`results` is its first seed).
    pub over_seeds: Option<crate::OverSeeds>,
}

impl RunInfo {
    /// The seeds to report: `over_seeds`, else the single run `results`.
    fn over(&self, results: &Results) -> crate::OverSeeds {
        self.over_seeds.clone().unwrap_or_else(|| {
            crate::OverSeeds::from_results(std::slice::from_ref(results), Vec::new())
        })
    }
}

/// The Markdown report: how it was made, tables, figures (linked as `figure_dir/file`)
/// and the extra sections.
///
/// ```
/// use glm_eval::report::{RunInfo, report_markdown};
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// let md = report_markdown(&r, &RunInfo::default(), &[], "");
/// assert!(md.contains("seed 1"));
/// ```
pub fn report_markdown(
    results: &Results,
    info: &RunInfo,
    figures: &[Figure],
    figure_dir: &str,
) -> String {
    let o = info.over(results);
    let mut s = String::from("# GLM line extraction benchmark (glm-eval)\n\n");
    if !info.command.is_empty() {
        s += &format!("Generated by `{}`.\n\n", info.command);
    }
    s += &format!(
        "World: {}; {} scans; {}; {} worker thread(s); whole run {:.1} s.\n\n",
        results.world,
        results.scans,
        seeds_text(&o),
        info.threads,
        info.run_seconds
    );
    s += &format!(
        "Timings are wall-clock times of the extract call alone, per scan, measured with \
         {} extractor call(s) running at once on this machine; they are comparable \
         between methods of this run, not with the thesis's Celeron 1.1 GHz.\n\n",
        info.threads
    );
    if !info.machine.is_empty() {
        s += &format!("Machine: {}.\n\n", info.machine);
    }
    s += "Correspondence rule (SPEC §4): each wall is moved into the sensor frame with the \
          true pose; an extracted line corresponds to the most similar wall among those \
          with abs Δα ≤ 5°, abs Δr ≤ 10 cm whose segment overlaps the extracted segment \
          (projected onto the wall line) by ≥ 50 % of its length. Assertiveness = \
          n_s / n_t (= precision); a wall is visible in a scan when ≥ 10 case-C readings \
          hit it over ≥ 20 cm; recall = detected visible walls / visible walls.\n\n";
    s += "## Table 5.4 — summary\n\n";
    s += &table_5_4_over(&o).to_markdown();
    let t = targets_table_over(&o);
    if !t.rows.is_empty() {
        s += "\n";
        s += &t.to_markdown();
    }
    s += "\n## Table 3.1 — every method\n\n";
    s += &table_3_1_over(&o).to_markdown();
    s += "\n";
    s += &thesis_table_3_1().to_markdown();
    let ab = ablation_table(results);
    if ab.rows.len() > 1 {
        s += "\n## Ablations of WSAC-GE\n\n";
        s += &ab.to_markdown();
    }
    s += "\n## Table 5.3 — per wall\n\n";
    s += &table_5_3_with(results, &o.short_walls).to_markdown();
    if !o.short_walls.is_empty() {
        s += SHORT_WALL_NOTE;
    }
    s += "\n";
    s += &thesis_table_5_3().to_markdown();
    if !figures.is_empty() {
        s += "\n## Figures\n\n";
        for f in figures {
            let path = if figure_dir.is_empty() {
                f.file.clone()
            } else {
                format!("{}/{}", figure_dir.trim_end_matches('/'), f.file)
            };
            s += &format!("![{}]({})\n\n*{}*\n\n", f.caption, path, f.caption);
        }
    }
    for (title, body) in &info.sections {
        s += &format!("\n## {title}\n\n{body}\n");
    }
    s
}

/// The self-contained HTML report: the same content as [`report_markdown`], with the
/// figures inline.
///
/// ```
/// use glm_eval::report::{Figure, RunInfo, report_html};
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// let f = Figure { file: "a.svg".into(), caption: "c".into(), svg: "<svg></svg>".into() };
/// let html = report_html(&r, &RunInfo::default(), &[f]);
/// assert!(html.contains("<svg></svg>") && html.starts_with("<!DOCTYPE html>"));
/// ```
pub fn report_html(results: &Results, info: &RunInfo, figures: &[Figure]) -> String {
    let o = info.over(results);
    let mut s = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>GLM line extraction benchmark</title><style>\
         body{font-family:sans-serif;max-width:80em;margin:1em auto;padding:0 1em}\
         table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;\
         padding:2px 6px;text-align:right}th{background:#eee}caption{font-weight:bold;\
         text-align:left;padding:4px 0}figure{margin:1em 0}pre{white-space:pre-wrap}\
         </style></head><body>\n<h1>GLM line extraction benchmark (glm-eval)</h1>\n",
    );
    if !info.command.is_empty() {
        s += &format!(
            "<p>Generated by <code>{}</code>.</p>\n",
            escape(&info.command)
        );
    }
    s += &format!(
        "<p>World: {}; {} scans; {}; {} worker thread(s); whole run {:.1} s. \
         Timings: wall-clock time of the extract call alone per scan. {}</p>\n",
        escape(&results.world),
        results.scans,
        escape(&seeds_text(&o)),
        info.threads,
        info.run_seconds,
        escape(&info.machine)
    );
    s += "<h2>Table 5.4 — summary</h2>\n";
    s += &table_5_4_over(&o).to_html();
    s += &targets_table_over(&o).to_html();
    s += "<h2>Table 3.1 — every method</h2>\n";
    s += &table_3_1_over(&o).to_html();
    s += &thesis_table_3_1().to_html();
    let ab = ablation_table(results);
    if ab.rows.len() > 1 {
        s += "<h2>Ablations of WSAC-GE</h2>\n";
        s += &ab.to_html();
    }
    s += "<h2>Table 5.3 — per wall</h2>\n";
    s += &table_5_3_with(results, &o.short_walls).to_html();
    if !o.short_walls.is_empty() {
        s += &markdown_html(SHORT_WALL_NOTE);
    }
    s += &thesis_table_5_3().to_html();
    if !figures.is_empty() {
        s += "<h2>Figures</h2>\n";
        for f in figures {
            s += &format!(
                "<figure>{}<figcaption>{}</figcaption></figure>\n",
                f.svg,
                escape(&f.caption)
            );
        }
    }
    for (title, body) in &info.sections {
        s += &format!("<h2>{}</h2>\n{}", escape(title), markdown_html(body));
    }
    s += "</body></html>\n";
    s
}

/// The Markdown of a report section as HTML: paragraphs, `- ` list items, fenced
/// code blocks and inline `code` (all the sections use).
///
/// ```
/// let html = glm_eval::report::markdown_html("Values:\n\n- `lt`:\n\n```text\nLt { a: 1 }\n```\n");
/// assert_eq!(html, "<p>Values:</p>\n<ul>\n<li><code>lt</code>:\n<pre>Lt { a: 1 }</pre></li>\n</ul>\n");
/// ```
pub fn markdown_html(md: &str) -> String {
    fn inline(text: &str) -> String {
        // Backticks alternate code and text.
        text.split('`')
            .enumerate()
            .map(|(k, part)| {
                if k % 2 == 1 {
                    format!("<code>{}</code>", escape(part))
                } else {
                    escape(part)
                }
            })
            .collect()
    }
    let mut out = String::new();
    let mut in_list = false;
    let mut in_item = false;
    let mut para: Vec<&str> = Vec::new();
    let mut lines = md.lines();
    let flush = |out: &mut String, para: &mut Vec<&str>| {
        if !para.is_empty() {
            out.push_str(&format!("<p>{}</p>\n", inline(&para.join(" "))));
            para.clear();
        }
    };
    while let Some(line) = lines.next() {
        if line.trim_start().starts_with("```") {
            flush(&mut out, &mut para);
            let code: Vec<&str> = lines
                .by_ref()
                .take_while(|l| !l.trim_start().starts_with("```"))
                .collect();
            out.push_str(&format!("\n<pre>{}</pre>", escape(&code.join("\n"))));
            if !in_item {
                out.push('\n');
            }
        } else if let Some(item) = line.strip_prefix("- ") {
            flush(&mut out, &mut para);
            if in_item {
                out.push_str("</li>\n");
            }
            if !in_list {
                out.push_str("<ul>\n");
                in_list = true;
            }
            out.push_str(&format!("<li>{}", inline(item)));
            in_item = true;
        } else if line.trim().is_empty() {
            flush(&mut out, &mut para);
        } else {
            if in_list && !line.starts_with(' ') {
                out.push_str("</li>\n</ul>\n");
                in_list = false;
                in_item = false;
            }
            para.push(line.trim());
        }
    }
    flush(&mut out, &mut para);
    if in_item {
        out.push_str("</li>\n");
    }
    if in_list {
        out.push_str("</ul>\n");
    }
    out
}

/// Writes `text` to `path` atomically through glm-io's [`glm_io::AtomicFile`] (a
/// temporary file in the same directory, synced, then renamed; removed on error),
/// creating the directory first. Every file glm-eval writes goes through it.
///
/// ```
/// let dir = std::env::temp_dir().join(format!("glm-eval-doc-write-{}", std::process::id()));
/// let path = dir.join("sub").join("out.md");
/// glm_eval::report::write_atomic(&path, "# hi\n").unwrap();
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "# hi\n");
/// # std::fs::remove_dir_all(&dir).ok();
/// ```
pub fn write_atomic(path: &std::path::Path, text: &str) -> Result<(), crate::EvalError> {
    use std::io::Write;
    let fail = |p: &std::path::Path, reason: String| crate::EvalError::Write {
        path: p.to_path_buf(),
        reason,
    };
    // glm-io's error already names the file: keep only its cause.
    let cause = |e: glm_io::WriteError| match e {
        glm_io::WriteError::Io { source, .. } => source.to_string(),
        other => other.to_string(),
    };
    let dir = path.parent().unwrap_or(std::path::Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| fail(dir, e.to_string()))?;
    let mut f = glm_io::AtomicFile::create(path).map_err(|e| fail(path, cause(e)))?;
    f.write_all(text.as_bytes())
        .map_err(|e| fail(path, e.to_string()))?;
    f.commit().map_err(|e| fail(path, cause(e)))?;
    Ok(())
}
