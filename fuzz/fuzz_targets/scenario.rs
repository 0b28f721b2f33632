//! Scenario bytes → parse → validate → every static planner → a short simulation.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| ppide_fuzz::scenario(data));
