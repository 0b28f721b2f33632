//! THE PAPER'S PUBLISHED VALUES, copied from its Tables 1 and 2 (rounds 6-11). Nothing here
//! is computed; it is printed beside our results and never used to compute them.

/// One published row: round, X1*, |X1 - X1*|, X2*, |X2 - X2*|, D.
pub type PaperRow = (usize, f64, f64, f64, f64, f64);

/// Table 1 (BP network).
pub const TABLE1_BP: [PaperRow; 6] = [
    (6, 3.3640, 0.0640, -3.6559, 0.0559, 0.4104),
    (7, 3.9000, 0.0, -4.9000, 0.0, 0.0001),
    (8, 4.5000, 0.0, -6.4000, 0.0, 0.0001),
    (9, 5.1000, 0.0, -8.1000, 0.0, 0.0001),
    (10, 5.7000, 0.0, -10.0000, 0.0, 0.0),
    (11, 6.3000, 0.0, -12.1000, 0.0, 0.0),
];

/// Table 2 (RBF network).
pub const TABLE2_RBF: [PaperRow; 6] = [
    (6, 2.9032, 0.3968, -3.3943, 0.2057, 1.4024),
    (7, 3.6950, 0.2050, -4.3712, 0.5288, 0.6668),
    (8, 4.3002, 0.1998, -6.8722, 0.4722, 0.7011),
    (9, 5.2771, 0.1771, -8.4720, 0.372, 0.4412),
    (10, 5.5893, 0.1107, -9.8923, 0.1077, 0.1558),
    (11, 6.2844, 0.0156, -12.2251, 0.1251, 0.0785),
];

/// Table 3, the paper's "Comparison of PPIDE algorithm and A* algorithm" (500 random
/// simulations each): (obstacles, vertices, PPIDE time cost s, PPIDE R, A* time cost s, A* R).
pub const TABLE3: [(usize, usize, f64, f64, f64, f64); 2] = [
    (10, 50, 44.6, 1.136, 89.7, 1.432),
    (50, 250, 123.8, 1.345, 201.5, 1.896),
];
