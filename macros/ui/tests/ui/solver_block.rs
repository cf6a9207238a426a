fn main() {
    let _ = mcmotion::motion! {
        robot "tests/ui/biped.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        contact left_foot: l_sole on ground, points rectangle(0.16, 0.08), at (0.0, 0.1, 0.0);
        contact right_foot: r_sole on ground, points rectangle(0.16, 0.08), at (0.0, -0.1, 0.0);
        phase stand: 0.8 s, 6 intervals, contacts [left_foot, right_foot];
        solver { max_iter: 200, tol: 1e-8, max_iter: 300, print_level: 10000000000 };
    };
}
