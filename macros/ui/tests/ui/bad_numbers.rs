fn main() {
    let _ = mcmotion::motion! {
        robot "tests/ui/biped.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.0 extent (1.0, -1.0, 0.1);
        contact left_foot: l_sole on ground, points rectangle(0.16, -0.08), friction -0.5;
        contact right_foot: r_sole on ground, points rectangle(0.16, 0.08);
        phase stand: 0.8 s, 6 intervals, contacts [left_foot, right_foot];
        cost { time: -1.0, jerk: 1e-6 };
    };
}
