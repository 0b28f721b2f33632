//! Trace bytes → parse → check → the HTML replay and the SVG strip.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| ppide_fuzz::trace(data));
