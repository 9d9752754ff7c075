//! Rendering of HIIRS studies: documents, tables, charts and text reports of the results
//! `hiirs-study` returns. It decides nothing.
#![warn(missing_docs)]

pub mod calibrate;
