//! The ETH/UCY crowd crossings count every crossing they attempt (issue 17, item 5): each
//! benchmark attempts `CROSSINGS` whole windows, and UNIV, whose first recording holds only 177
//! s, takes the rest from its second recording instead of losing them.

use ppide_pedestrians::BENCHMARKS;
use xtask::crowds::{CROSSING_SECONDS, CROSSINGS, attempts};

#[test]
fn every_benchmark_attempts_and_imports_all_its_crossings() {
    for (name, files) in BENCHMARKS {
        let a = attempts(files);
        assert_eq!(a.len(), CROSSINGS, "{name}");
        for (k, x) in a.iter().enumerate() {
            assert_eq!(x.index, k, "{name}");
            let p = x
                .problem
                .as_ref()
                .unwrap_or_else(|e| panic!("{name} {k}: {e}"));
            assert!(!p.obstacles.is_empty(), "{name} {k}: nobody recorded");
            assert_eq!(p.time_limit, CROSSING_SECONDS);
        }
    }
}

#[test]
fn univ_takes_its_last_crossings_from_its_second_recording() {
    let (_, files) = BENCHMARKS.iter().find(|(n, _)| *n == "UNIV").unwrap();
    let a = attempts(files);
    let from_first: Vec<f64> = a
        .iter()
        .filter(|x| x.file == files[0])
        .map(|x| x.from)
        .collect();
    // students001.txt is 177.2 s long: four whole windows of 40 s.
    assert_eq!(from_first, [0.0, 40.0, 80.0, 120.0]);
    assert!(a[4..].iter().all(|x| x.file == files[1]));
    assert_eq!(a[4].from, 0.0);
}

#[test]
fn an_unreadable_recording_fails_every_crossing_still_wanted_with_the_reason() {
    let a = attempts(&["no-such-recording.txt"]);
    assert_eq!(a.len(), CROSSINGS);
    for x in &a {
        let Err(e) = &x.problem else {
            panic!("crossing {} imported from nothing", x.index)
        };
        assert!(e.to_string().starts_with("no-such-recording.txt: "), "{e}");
    }
}
