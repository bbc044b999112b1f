//! Shell models shared by tests of several modules (the reference tire of the Python package,
//! built in Rust so that timing and regression tests of the eigen-solvers and of the nonlinear
//! equilibrium see the real problem).

use super::constraints::BoundaryCondition;
use super::geometry::{Meridian, Segment};
use super::laminate::{MassMoments, Wall};
use super::mesh::SegmentMesh;
use super::model::ShellModel;

/// The five walls of the reference tire, zone 0 (the wheel plate) to zone 4 (the crown): their
/// [A], [B], [D] and mass moments copied from Python.
fn reference_tire_walls() -> [Wall; 5] {
    let wall = |a, b, d, m: [f64; 3]| {
        Wall::from_abd(
            a,
            b,
            d,
            MassMoments {
                i0: m[0],
                i1: m[1],
                i2: m[2],
            },
        )
        .unwrap()
    };
    [
        wall(
            [
                [1392178377.5760894, 417653513.2728268, 0.0],
                [417653513.2728268, 1392178377.5760894, 0.0],
                [0.0, 0.0, 487262432.1516313],
            ],
            [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]],
            [
                [4345.557497194649, 1303.6672491583947, 0.0],
                [1303.6672491583947, 4345.557497194649, 0.0],
                [0.0, 0.0, 1520.9451240181272],
            ],
            [48.04360502519224, 0.0, 0.00014996371971599023],
        ),
        wall(
            [
                [2466828.2025178443, 61063.10486909077, 0.0],
                [61063.10486909077, 125889.61422701777, 0.0],
                [0.0, 0.0, 32531.073825503354],
            ],
            [
                [-3579.0421458612514, -32.206579925033736, 0.0],
                [-32.206579925033736, -67.63426342501148, 0.0],
                [0.0, 0.0, -17.89057046979867],
            ],
            [
                [16.09204943466734, 0.24440655210431894, 0.0],
                [0.24440655210431894, 0.5072507831211609, 0.0],
                [0.0, 0.0, 0.13220649647651006],
            ],
            [11.3608, -0.0006027000000000029, 8.751550933333331e-05],
        ),
        wall(
            [
                [1595203.5365120939, 16527.923314490574, 0.0],
                [16527.923314490574, 34577.81098487591, 0.0],
                [0.0, 0.0, 9103.489932885906],
            ],
            [
                [-1180.7097980611331, -4.70644386762869, 0.0],
                [-4.70644386762869, -10.240503915719705, 0.0],
                [0.0, 0.0, -2.8259395973154353],
            ],
            [
                [1.359567017840225, 0.029223932269327874, 0.0],
                [0.029223932269327874, 0.06034610133881629, 0.0],
                [0.0, 0.0, 0.015626474161073826],
            ],
            [6.1172, -0.00017789999999999993, 1.4162235666666665e-05],
        ),
        wall(
            [
                [1611653.0693453613, 24588.19440279166, 0.0],
                [24588.19440279166, 51027.34381814345, 0.0],
                [0.0, 0.0, 13298.120805369126],
            ],
            [
                [-3139.347723109725, -8.036765170894551, 0.0],
                [-8.036765170894551, -18.09627205528939, 0.0],
                [0.0, 0.0, -5.186845637583891],
            ],
            [
                [6.904902002165577, 0.11633185416975414, 0.0],
                [0.11633185416975414, 0.2410301541643577, 0.0],
                [0.0, 0.0, 0.06268454183445189],
            ],
            [
                9.017199999999999,
                -0.0002643999999999997,
                4.5690777333333326e-05,
            ],
        ),
        wall(
            [
                [2447901.5014015255, 6130278.549850423, 0.0],
                [6130278.549850423, 46069077.44499395, 0.0],
                [0.0, 0.0, 6113677.52198042],
            ],
            [
                [-10201.594776676646, -18337.47044486736, 0.0],
                [-18337.47044486736, -138099.93372895216, 0.0],
                [0.0, 0.0, -18314.21510285401],
            ],
            [
                [46.74249468422886, 57.48866534699733, 0.0],
                [57.48866534699733, 430.5473176468779, 0.0],
                [0.0, 0.0, 57.210428846761324],
            ],
            [
                14.885199999999998,
                -0.015152279999999994,
                0.00024067334933333323,
            ],
        ),
    ]
}

/// The twelve meridian segments of the full section, from the inner wheel plate through the
/// crown (segments 5 and 6 meet at the crown, z = 0) to the outer one.
fn reference_tire_segments() -> Vec<Segment> {
    vec![
        Segment::line([0.019, -0.076], [0.1715, -0.076]),
        Segment::arc(
            [0.1715, -0.076],
            [0.20500006000495244, -0.08650395580355477],
            [0.23200004395995258, 0.058279082605633276],
            true,
        ),
        Segment::arc(
            [0.20500006000495244, -0.08650395580355477],
            [0.2651000148036901, -0.08523230814336061],
            [0.23200004395995258, 0.058279082605633276],
            true,
        ),
        Segment::arc(
            [0.2651000148036901, -0.08523230814336061],
            [0.2918498, -0.0762911],
            [0.23200004395995258, 0.058279082605633276],
            true,
        ),
        Segment::arc(
            [0.2918498, -0.0762911],
            [0.3049388, -0.06],
            [0.28257402706361506, -0.05543483356806214],
            true,
        ),
        Segment::arc(
            [0.3049388, -0.06],
            [0.311, -0.0],
            [0.01099850314789097, -0.0],
            true,
        ),
        Segment::arc(
            [0.311, 0.0],
            [0.3049388, 0.06],
            [0.01099850314789097, 0.0],
            true,
        ),
        Segment::arc(
            [0.3049388, 0.06],
            [0.2918498, 0.0762911],
            [0.28257402706361506, 0.05543483356806214],
            true,
        ),
        Segment::arc(
            [0.2918498, 0.0762911],
            [0.2651000148036901, 0.08523230814336061],
            [0.23200004395995258, -0.058279082605633276],
            true,
        ),
        Segment::arc(
            [0.2651000148036901, 0.08523230814336061],
            [0.20500006000495244, 0.08650395580355477],
            [0.23200004395995258, -0.058279082605633276],
            true,
        ),
        Segment::arc(
            [0.20500006000495244, 0.08650395580355477],
            [0.1715, 0.076],
            [0.23200004395995258, -0.058279082605633276],
            true,
        ),
        Segment::line([0.1715, 0.076], [0.019, 0.076]),
    ]
}

/// The reference P185/80R13 tire-wheel unit of `python/tirefe/data/p185_80r13.toml` as
/// `Tire.shell_model()` builds it (full section, fixed wheel: the two wheel plates unloaded and
/// held at the hub), its [A], [B], [D] and geometry copied from Python so that the Rust timing
/// and regression tests see the real problem (laminated walls with coupling, 12 segments; 33
/// nodes, 150 reduced dof at n >= 1).
pub(crate) fn reference_tire() -> ShellModel {
    let walls = reference_tire_walls();
    let zone_wall = [0, 1, 2, 3, 3, 4, 4, 3, 3, 2, 1, 0];
    let elements = [1, 2, 3, 1, 1, 3, 3, 1, 1, 3, 2, 1];
    let last = elements.iter().sum::<usize>() + 10;
    let held = ["w", "u", "v", "beta"];
    ShellModel::new(
        Meridian::new(reference_tire_segments()).unwrap(),
        zone_wall.iter().map(|&i| walls[i]).collect(),
        &elements.map(SegmentMesh::uniform),
        vec![
            BoundaryCondition::new(0, &held).unwrap(),
            BoundaryCondition::new(last, &held).unwrap(),
        ],
        vec![],
    )
    .unwrap()
    .with_loaded_zones((0..12).map(|i| i != 0 && i != 11).collect())
    .unwrap()
}

/// The half section of [`reference_tire`] (`Tire.shell_model(section="half")`, symmetric
/// modes): the first six segments, from the hub of the inner wheel plate (held) to the crown
/// with the symmetric condition there (u = beta = dv/ds = 0); 17 nodes, 75 reduced dof at
/// n >= 1.
pub(crate) fn reference_tire_half() -> ShellModel {
    reference_tire_half_refined(0)
}

/// [`reference_tire_half`] with `extra` more elements spread over its segments (6 more dof
/// each), for measurements between 75 and ~150 dof.
pub(crate) fn reference_tire_half_refined(extra: usize) -> ShellModel {
    let walls = reference_tire_walls();
    let zone_wall = [0, 1, 2, 3, 3, 4];
    let mut elements = [1, 2, 3, 1, 1, 3];
    // Crown, sidewall, lower sidewall, shoulder, in turn.
    for k in 0..extra {
        elements[[5, 2, 1, 3, 4][k % 5]] += 1;
    }
    // Every joint of the half section is split (kinks and changes of curvature or wall).
    let last = elements.iter().sum::<usize>() + 5;
    let segments = reference_tire_segments()[..6].to_vec();
    ShellModel::new(
        Meridian::new(segments).unwrap(),
        zone_wall.iter().map(|&i| walls[i]).collect(),
        &elements.map(SegmentMesh::uniform),
        vec![
            BoundaryCondition::new(0, &["w", "u", "v", "beta"]).unwrap(),
            BoundaryCondition::new(last, &["u", "beta", "dv"]).unwrap(),
        ],
        vec![],
    )
    .unwrap()
    .with_loaded_zones((0..6).map(|i| i != 0).collect())
    .unwrap()
}
