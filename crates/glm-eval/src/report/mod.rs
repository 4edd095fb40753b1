//! The thesis's comparison tables, ours beside the published ones, and the report
//! files (report.md, report.html) of a benchmark run (SPEC §4; thesis tables 3.1, 5.3,
//! 5.4).
//!
//! Tables are built as [`Table`]s and rendered either as Markdown (also what the
//! terminal shows) or as HTML.
//!
//! - rendering: [`Table`] (Markdown, HTML), [`escape`], [`display_name`];
//! - the thesis's reference data: [`THESIS_5_4`], [`THESIS_3_1`], [`THESIS_5_3`] and
//!   their tables;
//! - our tables: [`table_5_3`], [`table_5_4`], [`table_3_1`], [`ablation_table`],
//!   [`targets_table`], [`terminal_tables`];
//! - writing: [`report_markdown`], [`report_html`], [`replace_marked`],
//!   [`write_atomic`].
mod table;
mod tables;
mod thesis;
mod write;

pub use table::{Table, display_name, escape};
pub use tables::{
    OUR_5_4_METHODS, ablation_table, table_3_1, table_3_1_over, table_5_3, table_5_3_with,
    table_5_4, table_5_4_over, targets_table, targets_table_over, terminal_tables,
    terminal_tables_over,
};
pub use thesis::{
    THESIS_3_1, THESIS_5_3, THESIS_5_4, THESIS_METHODS, Thesis31, Thesis53Row, Thesis54,
    thesis_table_3_1, thesis_table_5_3,
};
pub use write::{
    Figure, MarkerError, RunInfo, markdown_html, replace_marked, report_html, report_markdown,
    write_atomic,
};
