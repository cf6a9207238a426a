fn main() {
    let _ = mcmotion::motion! {
        robot "tests/ui/biped.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        contact left_foot: l_sole on ground, points rectangle(0.16, 0.08), at (0.0, 0.1, 0.0);
        contact right_foot: r_sole on ground, points rectangle(0.16, 0.08), at (0.0, -0.1, 0.0);
        surface ground at (0.0, 0.0, 0.1) friction 0.5;
        contact left_foot: l_sole on ground, points rectangle(0.16, 0.08);
        contact hand: l_hand_tip on ground, points [(0.0, 0.0, 0.0)], x free, x = 0.2, at (0.0, 0.0, 0.0), at (0.1, 0.0, 0.0);
        phase stand: 0.8 s, 6 intervals, contacts [left_foot, right_foot, left_foot];
        phase stand: 0.8 s, 6 intervals, contacts [left_foot];
        constraint posture at end of stand { knee_l: 0.3, knee_l: 0.4 };
    };
}
