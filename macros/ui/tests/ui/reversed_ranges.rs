fn main() {
    let _ = mcmotion::motion! {
        robot "tests/ui/biped.urdf" with free_flyer;
        surface ground at (0.0, 0.0, 0.0) friction 0.8;
        contact left_foot: l_sole on ground, points rectangle(0.16, 0.08), at (0.0, 0.1, 0.0);
        contact right_foot: r_sole on ground, points rectangle(0.16, 0.08), at (0.0, -0.1, 0.0);
        contact hand: l_hand_tip on ground, points [(0.0, 0.0, 0.0)], x free(0.6..0.3);
        phase stand: 0.8 s, 6 intervals, contacts [left_foot, right_foot];
        phase lift: 2.0..0.5 s, 6 intervals, contacts [left_foot, right_foot, hand];
        constraint base_wrench.fz in 580.0..560.0;
        constraint com.z in 5.0..1.0 during [stand];
    };
}
