fn main() {
    let _ = mcmotion::motion! {
        robot "tests/ui/biped.urdf" with fixed_base;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        contact left_foot: l_sole on ground, points rectangle(0.16, 0.08);
        phase stand: 0.8 s, 6 intervals, contacts [left_foot];
        constraint base_wrench.fz in 560.0..580.0;
    };
}
