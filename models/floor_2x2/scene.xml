<mujoco model="omnitwin_floor">
  <compiler angle="radian" meshdir="assets"/>

  <option timestep="0.001" impratio="10" integrator="discrete" cone="elliptic"/>

  <size memory="67695984"/>

  <default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1"/>
    </default>
    <default class="collision">
      <geom friction="0.8" solref="0.004"/>
      <default class="roller">
        <joint damping="2e-05"/>
        <geom contype="2" conaffinity="0"/>
      </default>
      <default class="package">
        <geom conaffinity="7"/>
      </default>
      <default class="obstacle">
        <geom contype="4" conaffinity="0"/>
      </default>
    </default>
    <default class="axle">
      <joint damping="0.3"/>
    </default>
  </default>

  <asset>
    <mesh name="chassis" content_type="model/obj" file="chassis.obj"/>
  </asset>

  <worldbody>
    <geom name="ground_visual" class="visual" size="0.77 0.66 0.1" pos="0.27 0.16 0" type="plane" rgba="0.3 0.3 0.32 1"/>
    <light name="sun" pos="0.27 0.16 8" type="directional"/>
    <geom name="m0000_chassis_visual" class="visual" quat="1 0 0 0" type="mesh" rgba="0.55 0.57 0.6 1" mesh="chassis"/>
    <body name="m0000_wheel0_hub" pos="0.06 0.103923 0.05" quat="0.612372 0.353553 -0.612372 0.353553">
      <inertial pos="0 0 0" mass="0.05" diaginertia="1.65398e-05 1.65398e-05 2.75664e-05"/>
      <joint name="m0000_wheel0_axle" class="axle"/>
      <geom name="m0000_wheel0_hub_visual" class="visual" size="0.0176 0.015" type="cylinder" rgba="0.2 0.2 0.25 1"/>
      <body name="m0000_wheel0_roller_a0" pos="0.022 0 -0.0075" quat="0.707107 -0.707107 0 0">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel0_roller_a0_hinge" class="roller"/>
        <geom name="m0000_wheel0_roller_a0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel0_roller_a1" pos="0.0155563 0.0155563 -0.0075" quat="0.653281 -0.653281 -0.270598 0.270598">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel0_roller_a1_hinge" class="roller"/>
        <geom name="m0000_wheel0_roller_a1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel0_roller_a2" pos="0 0.022 -0.0075" quat="0.5 -0.5 -0.5 0.5">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel0_roller_a2_hinge" class="roller"/>
        <geom name="m0000_wheel0_roller_a2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel0_roller_a3" pos="-0.0155563 0.0155563 -0.0075" quat="0.270598 -0.270598 -0.653281 0.653281">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel0_roller_a3_hinge" class="roller"/>
        <geom name="m0000_wheel0_roller_a3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel0_roller_a4" pos="-0.022 0 -0.0075" quat="0 0 -0.707107 0.707107">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel0_roller_a4_hinge" class="roller"/>
        <geom name="m0000_wheel0_roller_a4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel0_roller_a5" pos="-0.0155563 -0.0155563 -0.0075" quat="-0.270598 0.270598 -0.653281 0.653281">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel0_roller_a5_hinge" class="roller"/>
        <geom name="m0000_wheel0_roller_a5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel0_roller_a6" pos="0 -0.022 -0.0075" quat="-0.5 0.5 -0.5 0.5">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel0_roller_a6_hinge" class="roller"/>
        <geom name="m0000_wheel0_roller_a6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel0_roller_a7" pos="0.0155563 -0.0155563 -0.0075" quat="0.653281 -0.653281 0.270598 -0.270598">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel0_roller_a7_hinge" class="roller"/>
        <geom name="m0000_wheel0_roller_a7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel0_roller_b0" pos="0.0203253 0.00841904 0.0075" quat="0.69352 -0.69352 -0.13795 0.13795">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel0_roller_b0_hinge" class="roller"/>
        <geom name="m0000_wheel0_roller_b0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel0_roller_b1" pos="0.00841904 0.0203253 0.0075" quat="0.587938 -0.587938 -0.392847 0.392847">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel0_roller_b1_hinge" class="roller"/>
        <geom name="m0000_wheel0_roller_b1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel0_roller_b2" pos="-0.00841904 0.0203253 0.0075" quat="0.392847 -0.392847 -0.587938 0.587938">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel0_roller_b2_hinge" class="roller"/>
        <geom name="m0000_wheel0_roller_b2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel0_roller_b3" pos="-0.0203253 0.00841904 0.0075" quat="0.13795 -0.13795 -0.69352 0.69352">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel0_roller_b3_hinge" class="roller"/>
        <geom name="m0000_wheel0_roller_b3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel0_roller_b4" pos="-0.0203253 -0.00841904 0.0075" quat="-0.13795 0.13795 -0.69352 0.69352">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel0_roller_b4_hinge" class="roller"/>
        <geom name="m0000_wheel0_roller_b4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel0_roller_b5" pos="-0.00841904 -0.0203253 0.0075" quat="-0.392847 0.392847 -0.587938 0.587938">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel0_roller_b5_hinge" class="roller"/>
        <geom name="m0000_wheel0_roller_b5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel0_roller_b6" pos="0.00841904 -0.0203253 0.0075" quat="0.587938 -0.587938 0.392847 -0.392847">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel0_roller_b6_hinge" class="roller"/>
        <geom name="m0000_wheel0_roller_b6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel0_roller_b7" pos="0.0203253 -0.00841904 0.0075" quat="0.69352 -0.69352 0.13795 -0.13795">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel0_roller_b7_hinge" class="roller"/>
        <geom name="m0000_wheel0_roller_b7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
    </body>
    <body name="m0000_wheel1_hub" pos="-0.12 0 0.05" quat="0 0.707107 0 0.707107">
      <inertial pos="0 0 0" mass="0.05" diaginertia="1.65398e-05 1.65398e-05 2.75664e-05"/>
      <joint name="m0000_wheel1_axle" class="axle"/>
      <geom name="m0000_wheel1_hub_visual" class="visual" size="0.0176 0.015" type="cylinder" rgba="0.2 0.2 0.25 1"/>
      <body name="m0000_wheel1_roller_a0" pos="0.022 0 -0.0075" quat="0.707107 -0.707107 0 0">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel1_roller_a0_hinge" class="roller"/>
        <geom name="m0000_wheel1_roller_a0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel1_roller_a1" pos="0.0155563 0.0155563 -0.0075" quat="0.653281 -0.653281 -0.270598 0.270598">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel1_roller_a1_hinge" class="roller"/>
        <geom name="m0000_wheel1_roller_a1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel1_roller_a2" pos="0 0.022 -0.0075" quat="0.5 -0.5 -0.5 0.5">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel1_roller_a2_hinge" class="roller"/>
        <geom name="m0000_wheel1_roller_a2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel1_roller_a3" pos="-0.0155563 0.0155563 -0.0075" quat="0.270598 -0.270598 -0.653281 0.653281">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel1_roller_a3_hinge" class="roller"/>
        <geom name="m0000_wheel1_roller_a3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel1_roller_a4" pos="-0.022 0 -0.0075" quat="0 0 -0.707107 0.707107">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel1_roller_a4_hinge" class="roller"/>
        <geom name="m0000_wheel1_roller_a4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel1_roller_a5" pos="-0.0155563 -0.0155563 -0.0075" quat="-0.270598 0.270598 -0.653281 0.653281">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel1_roller_a5_hinge" class="roller"/>
        <geom name="m0000_wheel1_roller_a5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel1_roller_a6" pos="0 -0.022 -0.0075" quat="-0.5 0.5 -0.5 0.5">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel1_roller_a6_hinge" class="roller"/>
        <geom name="m0000_wheel1_roller_a6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel1_roller_a7" pos="0.0155563 -0.0155563 -0.0075" quat="0.653281 -0.653281 0.270598 -0.270598">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel1_roller_a7_hinge" class="roller"/>
        <geom name="m0000_wheel1_roller_a7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel1_roller_b0" pos="0.0203253 0.00841904 0.0075" quat="0.69352 -0.69352 -0.13795 0.13795">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel1_roller_b0_hinge" class="roller"/>
        <geom name="m0000_wheel1_roller_b0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel1_roller_b1" pos="0.00841904 0.0203253 0.0075" quat="0.587938 -0.587938 -0.392847 0.392847">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel1_roller_b1_hinge" class="roller"/>
        <geom name="m0000_wheel1_roller_b1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel1_roller_b2" pos="-0.00841904 0.0203253 0.0075" quat="0.392847 -0.392847 -0.587938 0.587938">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel1_roller_b2_hinge" class="roller"/>
        <geom name="m0000_wheel1_roller_b2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel1_roller_b3" pos="-0.0203253 0.00841904 0.0075" quat="0.13795 -0.13795 -0.69352 0.69352">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel1_roller_b3_hinge" class="roller"/>
        <geom name="m0000_wheel1_roller_b3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel1_roller_b4" pos="-0.0203253 -0.00841904 0.0075" quat="-0.13795 0.13795 -0.69352 0.69352">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel1_roller_b4_hinge" class="roller"/>
        <geom name="m0000_wheel1_roller_b4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel1_roller_b5" pos="-0.00841904 -0.0203253 0.0075" quat="-0.392847 0.392847 -0.587938 0.587938">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel1_roller_b5_hinge" class="roller"/>
        <geom name="m0000_wheel1_roller_b5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel1_roller_b6" pos="0.00841904 -0.0203253 0.0075" quat="0.587938 -0.587938 0.392847 -0.392847">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel1_roller_b6_hinge" class="roller"/>
        <geom name="m0000_wheel1_roller_b6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel1_roller_b7" pos="0.0203253 -0.00841904 0.0075" quat="0.69352 -0.69352 0.13795 -0.13795">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel1_roller_b7_hinge" class="roller"/>
        <geom name="m0000_wheel1_roller_b7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
    </body>
    <body name="m0000_wheel2_hub" pos="0.06 -0.103923 0.05" quat="0.612372 -0.353553 -0.612372 -0.353553">
      <inertial pos="0 0 0" mass="0.05" diaginertia="1.65398e-05 1.65398e-05 2.75664e-05"/>
      <joint name="m0000_wheel2_axle" class="axle"/>
      <geom name="m0000_wheel2_hub_visual" class="visual" size="0.0176 0.015" type="cylinder" rgba="0.2 0.2 0.25 1"/>
      <body name="m0000_wheel2_roller_a0" pos="0.022 0 -0.0075" quat="0.707107 -0.707107 0 0">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel2_roller_a0_hinge" class="roller"/>
        <geom name="m0000_wheel2_roller_a0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel2_roller_a1" pos="0.0155563 0.0155563 -0.0075" quat="0.653281 -0.653281 -0.270598 0.270598">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel2_roller_a1_hinge" class="roller"/>
        <geom name="m0000_wheel2_roller_a1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel2_roller_a2" pos="0 0.022 -0.0075" quat="0.5 -0.5 -0.5 0.5">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel2_roller_a2_hinge" class="roller"/>
        <geom name="m0000_wheel2_roller_a2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel2_roller_a3" pos="-0.0155563 0.0155563 -0.0075" quat="0.270598 -0.270598 -0.653281 0.653281">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel2_roller_a3_hinge" class="roller"/>
        <geom name="m0000_wheel2_roller_a3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel2_roller_a4" pos="-0.022 0 -0.0075" quat="0 0 -0.707107 0.707107">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel2_roller_a4_hinge" class="roller"/>
        <geom name="m0000_wheel2_roller_a4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel2_roller_a5" pos="-0.0155563 -0.0155563 -0.0075" quat="-0.270598 0.270598 -0.653281 0.653281">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel2_roller_a5_hinge" class="roller"/>
        <geom name="m0000_wheel2_roller_a5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel2_roller_a6" pos="0 -0.022 -0.0075" quat="-0.5 0.5 -0.5 0.5">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel2_roller_a6_hinge" class="roller"/>
        <geom name="m0000_wheel2_roller_a6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel2_roller_a7" pos="0.0155563 -0.0155563 -0.0075" quat="0.653281 -0.653281 0.270598 -0.270598">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel2_roller_a7_hinge" class="roller"/>
        <geom name="m0000_wheel2_roller_a7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
      </body>
      <body name="m0000_wheel2_roller_b0" pos="0.0203253 0.00841904 0.0075" quat="0.69352 -0.69352 -0.13795 0.13795">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel2_roller_b0_hinge" class="roller"/>
        <geom name="m0000_wheel2_roller_b0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel2_roller_b1" pos="0.00841904 0.0203253 0.0075" quat="0.587938 -0.587938 -0.392847 0.392847">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel2_roller_b1_hinge" class="roller"/>
        <geom name="m0000_wheel2_roller_b1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel2_roller_b2" pos="-0.00841904 0.0203253 0.0075" quat="0.392847 -0.392847 -0.587938 0.587938">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel2_roller_b2_hinge" class="roller"/>
        <geom name="m0000_wheel2_roller_b2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel2_roller_b3" pos="-0.0203253 0.00841904 0.0075" quat="0.13795 -0.13795 -0.69352 0.69352">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel2_roller_b3_hinge" class="roller"/>
        <geom name="m0000_wheel2_roller_b3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel2_roller_b4" pos="-0.0203253 -0.00841904 0.0075" quat="-0.13795 0.13795 -0.69352 0.69352">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel2_roller_b4_hinge" class="roller"/>
        <geom name="m0000_wheel2_roller_b4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel2_roller_b5" pos="-0.00841904 -0.0203253 0.0075" quat="-0.392847 0.392847 -0.587938 0.587938">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel2_roller_b5_hinge" class="roller"/>
        <geom name="m0000_wheel2_roller_b5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel2_roller_b6" pos="0.00841904 -0.0203253 0.0075" quat="0.587938 -0.587938 0.392847 -0.392847">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel2_roller_b6_hinge" class="roller"/>
        <geom name="m0000_wheel2_roller_b6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
      <body name="m0000_wheel2_roller_b7" pos="0.0203253 -0.00841904 0.0075" quat="0.69352 -0.69352 0.13795 -0.13795">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
        <joint name="m0000_wheel2_roller_b7_hinge" class="roller"/>
        <geom name="m0000_wheel2_roller_b7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
      </body>
    </body>
    <frame pos="0.36 0 0">
      <geom name="m0001_chassis_visual" class="visual" quat="1 0 0 0" type="mesh" rgba="0.55 0.57 0.6 1" mesh="chassis"/>
      <body name="m0001_wheel0_hub" pos="0.06 0.103923 0.05" quat="0.612372 0.353553 -0.612372 0.353553">
        <inertial pos="0 0 0" mass="0.05" diaginertia="1.65398e-05 1.65398e-05 2.75664e-05"/>
        <joint name="m0001_wheel0_axle" class="axle"/>
        <geom name="m0001_wheel0_hub_visual" class="visual" size="0.0176 0.015" type="cylinder" rgba="0.2 0.2 0.25 1"/>
        <body name="m0001_wheel0_roller_a0" pos="0.022 0 -0.0075" quat="0.707107 -0.707107 0 0">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel0_roller_a0_hinge" class="roller"/>
          <geom name="m0001_wheel0_roller_a0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel0_roller_a1" pos="0.0155563 0.0155563 -0.0075" quat="0.653281 -0.653281 -0.270598 0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel0_roller_a1_hinge" class="roller"/>
          <geom name="m0001_wheel0_roller_a1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel0_roller_a2" pos="0 0.022 -0.0075" quat="0.5 -0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel0_roller_a2_hinge" class="roller"/>
          <geom name="m0001_wheel0_roller_a2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel0_roller_a3" pos="-0.0155563 0.0155563 -0.0075" quat="0.270598 -0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel0_roller_a3_hinge" class="roller"/>
          <geom name="m0001_wheel0_roller_a3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel0_roller_a4" pos="-0.022 0 -0.0075" quat="0 0 -0.707107 0.707107">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel0_roller_a4_hinge" class="roller"/>
          <geom name="m0001_wheel0_roller_a4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel0_roller_a5" pos="-0.0155563 -0.0155563 -0.0075" quat="-0.270598 0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel0_roller_a5_hinge" class="roller"/>
          <geom name="m0001_wheel0_roller_a5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel0_roller_a6" pos="0 -0.022 -0.0075" quat="-0.5 0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel0_roller_a6_hinge" class="roller"/>
          <geom name="m0001_wheel0_roller_a6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel0_roller_a7" pos="0.0155563 -0.0155563 -0.0075" quat="0.653281 -0.653281 0.270598 -0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel0_roller_a7_hinge" class="roller"/>
          <geom name="m0001_wheel0_roller_a7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel0_roller_b0" pos="0.0203253 0.00841904 0.0075" quat="0.69352 -0.69352 -0.13795 0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel0_roller_b0_hinge" class="roller"/>
          <geom name="m0001_wheel0_roller_b0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel0_roller_b1" pos="0.00841904 0.0203253 0.0075" quat="0.587938 -0.587938 -0.392847 0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel0_roller_b1_hinge" class="roller"/>
          <geom name="m0001_wheel0_roller_b1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel0_roller_b2" pos="-0.00841904 0.0203253 0.0075" quat="0.392847 -0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel0_roller_b2_hinge" class="roller"/>
          <geom name="m0001_wheel0_roller_b2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel0_roller_b3" pos="-0.0203253 0.00841904 0.0075" quat="0.13795 -0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel0_roller_b3_hinge" class="roller"/>
          <geom name="m0001_wheel0_roller_b3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel0_roller_b4" pos="-0.0203253 -0.00841904 0.0075" quat="-0.13795 0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel0_roller_b4_hinge" class="roller"/>
          <geom name="m0001_wheel0_roller_b4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel0_roller_b5" pos="-0.00841904 -0.0203253 0.0075" quat="-0.392847 0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel0_roller_b5_hinge" class="roller"/>
          <geom name="m0001_wheel0_roller_b5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel0_roller_b6" pos="0.00841904 -0.0203253 0.0075" quat="0.587938 -0.587938 0.392847 -0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel0_roller_b6_hinge" class="roller"/>
          <geom name="m0001_wheel0_roller_b6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel0_roller_b7" pos="0.0203253 -0.00841904 0.0075" quat="0.69352 -0.69352 0.13795 -0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel0_roller_b7_hinge" class="roller"/>
          <geom name="m0001_wheel0_roller_b7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
      </body>
      <body name="m0001_wheel1_hub" pos="-0.12 0 0.05" quat="0 0.707107 0 0.707107">
        <inertial pos="0 0 0" mass="0.05" diaginertia="1.65398e-05 1.65398e-05 2.75664e-05"/>
        <joint name="m0001_wheel1_axle" class="axle"/>
        <geom name="m0001_wheel1_hub_visual" class="visual" size="0.0176 0.015" type="cylinder" rgba="0.2 0.2 0.25 1"/>
        <body name="m0001_wheel1_roller_a0" pos="0.022 0 -0.0075" quat="0.707107 -0.707107 0 0">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel1_roller_a0_hinge" class="roller"/>
          <geom name="m0001_wheel1_roller_a0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel1_roller_a1" pos="0.0155563 0.0155563 -0.0075" quat="0.653281 -0.653281 -0.270598 0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel1_roller_a1_hinge" class="roller"/>
          <geom name="m0001_wheel1_roller_a1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel1_roller_a2" pos="0 0.022 -0.0075" quat="0.5 -0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel1_roller_a2_hinge" class="roller"/>
          <geom name="m0001_wheel1_roller_a2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel1_roller_a3" pos="-0.0155563 0.0155563 -0.0075" quat="0.270598 -0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel1_roller_a3_hinge" class="roller"/>
          <geom name="m0001_wheel1_roller_a3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel1_roller_a4" pos="-0.022 0 -0.0075" quat="0 0 -0.707107 0.707107">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel1_roller_a4_hinge" class="roller"/>
          <geom name="m0001_wheel1_roller_a4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel1_roller_a5" pos="-0.0155563 -0.0155563 -0.0075" quat="-0.270598 0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel1_roller_a5_hinge" class="roller"/>
          <geom name="m0001_wheel1_roller_a5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel1_roller_a6" pos="0 -0.022 -0.0075" quat="-0.5 0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel1_roller_a6_hinge" class="roller"/>
          <geom name="m0001_wheel1_roller_a6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel1_roller_a7" pos="0.0155563 -0.0155563 -0.0075" quat="0.653281 -0.653281 0.270598 -0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel1_roller_a7_hinge" class="roller"/>
          <geom name="m0001_wheel1_roller_a7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel1_roller_b0" pos="0.0203253 0.00841904 0.0075" quat="0.69352 -0.69352 -0.13795 0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel1_roller_b0_hinge" class="roller"/>
          <geom name="m0001_wheel1_roller_b0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel1_roller_b1" pos="0.00841904 0.0203253 0.0075" quat="0.587938 -0.587938 -0.392847 0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel1_roller_b1_hinge" class="roller"/>
          <geom name="m0001_wheel1_roller_b1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel1_roller_b2" pos="-0.00841904 0.0203253 0.0075" quat="0.392847 -0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel1_roller_b2_hinge" class="roller"/>
          <geom name="m0001_wheel1_roller_b2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel1_roller_b3" pos="-0.0203253 0.00841904 0.0075" quat="0.13795 -0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel1_roller_b3_hinge" class="roller"/>
          <geom name="m0001_wheel1_roller_b3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel1_roller_b4" pos="-0.0203253 -0.00841904 0.0075" quat="-0.13795 0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel1_roller_b4_hinge" class="roller"/>
          <geom name="m0001_wheel1_roller_b4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel1_roller_b5" pos="-0.00841904 -0.0203253 0.0075" quat="-0.392847 0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel1_roller_b5_hinge" class="roller"/>
          <geom name="m0001_wheel1_roller_b5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel1_roller_b6" pos="0.00841904 -0.0203253 0.0075" quat="0.587938 -0.587938 0.392847 -0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel1_roller_b6_hinge" class="roller"/>
          <geom name="m0001_wheel1_roller_b6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel1_roller_b7" pos="0.0203253 -0.00841904 0.0075" quat="0.69352 -0.69352 0.13795 -0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel1_roller_b7_hinge" class="roller"/>
          <geom name="m0001_wheel1_roller_b7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
      </body>
      <body name="m0001_wheel2_hub" pos="0.06 -0.103923 0.05" quat="0.612372 -0.353553 -0.612372 -0.353553">
        <inertial pos="0 0 0" mass="0.05" diaginertia="1.65398e-05 1.65398e-05 2.75664e-05"/>
        <joint name="m0001_wheel2_axle" class="axle"/>
        <geom name="m0001_wheel2_hub_visual" class="visual" size="0.0176 0.015" type="cylinder" rgba="0.2 0.2 0.25 1"/>
        <body name="m0001_wheel2_roller_a0" pos="0.022 0 -0.0075" quat="0.707107 -0.707107 0 0">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel2_roller_a0_hinge" class="roller"/>
          <geom name="m0001_wheel2_roller_a0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel2_roller_a1" pos="0.0155563 0.0155563 -0.0075" quat="0.653281 -0.653281 -0.270598 0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel2_roller_a1_hinge" class="roller"/>
          <geom name="m0001_wheel2_roller_a1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel2_roller_a2" pos="0 0.022 -0.0075" quat="0.5 -0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel2_roller_a2_hinge" class="roller"/>
          <geom name="m0001_wheel2_roller_a2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel2_roller_a3" pos="-0.0155563 0.0155563 -0.0075" quat="0.270598 -0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel2_roller_a3_hinge" class="roller"/>
          <geom name="m0001_wheel2_roller_a3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel2_roller_a4" pos="-0.022 0 -0.0075" quat="0 0 -0.707107 0.707107">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel2_roller_a4_hinge" class="roller"/>
          <geom name="m0001_wheel2_roller_a4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel2_roller_a5" pos="-0.0155563 -0.0155563 -0.0075" quat="-0.270598 0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel2_roller_a5_hinge" class="roller"/>
          <geom name="m0001_wheel2_roller_a5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel2_roller_a6" pos="0 -0.022 -0.0075" quat="-0.5 0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel2_roller_a6_hinge" class="roller"/>
          <geom name="m0001_wheel2_roller_a6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel2_roller_a7" pos="0.0155563 -0.0155563 -0.0075" quat="0.653281 -0.653281 0.270598 -0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel2_roller_a7_hinge" class="roller"/>
          <geom name="m0001_wheel2_roller_a7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0001_wheel2_roller_b0" pos="0.0203253 0.00841904 0.0075" quat="0.69352 -0.69352 -0.13795 0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel2_roller_b0_hinge" class="roller"/>
          <geom name="m0001_wheel2_roller_b0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel2_roller_b1" pos="0.00841904 0.0203253 0.0075" quat="0.587938 -0.587938 -0.392847 0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel2_roller_b1_hinge" class="roller"/>
          <geom name="m0001_wheel2_roller_b1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel2_roller_b2" pos="-0.00841904 0.0203253 0.0075" quat="0.392847 -0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel2_roller_b2_hinge" class="roller"/>
          <geom name="m0001_wheel2_roller_b2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel2_roller_b3" pos="-0.0203253 0.00841904 0.0075" quat="0.13795 -0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel2_roller_b3_hinge" class="roller"/>
          <geom name="m0001_wheel2_roller_b3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel2_roller_b4" pos="-0.0203253 -0.00841904 0.0075" quat="-0.13795 0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel2_roller_b4_hinge" class="roller"/>
          <geom name="m0001_wheel2_roller_b4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel2_roller_b5" pos="-0.00841904 -0.0203253 0.0075" quat="-0.392847 0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel2_roller_b5_hinge" class="roller"/>
          <geom name="m0001_wheel2_roller_b5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel2_roller_b6" pos="0.00841904 -0.0203253 0.0075" quat="0.587938 -0.587938 0.392847 -0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel2_roller_b6_hinge" class="roller"/>
          <geom name="m0001_wheel2_roller_b6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0001_wheel2_roller_b7" pos="0.0203253 -0.00841904 0.0075" quat="0.69352 -0.69352 0.13795 -0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0001_wheel2_roller_b7_hinge" class="roller"/>
          <geom name="m0001_wheel2_roller_b7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
      </body>
    </frame>
    <frame pos="0.18 0.311769 0">
      <geom name="m0002_chassis_visual" class="visual" quat="1 0 0 0" type="mesh" rgba="0.55 0.57 0.6 1" mesh="chassis"/>
      <body name="m0002_wheel0_hub" pos="0.06 0.103923 0.05" quat="0.612372 0.353553 -0.612372 0.353553">
        <inertial pos="0 0 0" mass="0.05" diaginertia="1.65398e-05 1.65398e-05 2.75664e-05"/>
        <joint name="m0002_wheel0_axle" class="axle"/>
        <geom name="m0002_wheel0_hub_visual" class="visual" size="0.0176 0.015" type="cylinder" rgba="0.2 0.2 0.25 1"/>
        <body name="m0002_wheel0_roller_a0" pos="0.022 0 -0.0075" quat="0.707107 -0.707107 0 0">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel0_roller_a0_hinge" class="roller"/>
          <geom name="m0002_wheel0_roller_a0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel0_roller_a1" pos="0.0155563 0.0155563 -0.0075" quat="0.653281 -0.653281 -0.270598 0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel0_roller_a1_hinge" class="roller"/>
          <geom name="m0002_wheel0_roller_a1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel0_roller_a2" pos="0 0.022 -0.0075" quat="0.5 -0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel0_roller_a2_hinge" class="roller"/>
          <geom name="m0002_wheel0_roller_a2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel0_roller_a3" pos="-0.0155563 0.0155563 -0.0075" quat="0.270598 -0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel0_roller_a3_hinge" class="roller"/>
          <geom name="m0002_wheel0_roller_a3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel0_roller_a4" pos="-0.022 0 -0.0075" quat="0 0 -0.707107 0.707107">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel0_roller_a4_hinge" class="roller"/>
          <geom name="m0002_wheel0_roller_a4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel0_roller_a5" pos="-0.0155563 -0.0155563 -0.0075" quat="-0.270598 0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel0_roller_a5_hinge" class="roller"/>
          <geom name="m0002_wheel0_roller_a5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel0_roller_a6" pos="0 -0.022 -0.0075" quat="-0.5 0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel0_roller_a6_hinge" class="roller"/>
          <geom name="m0002_wheel0_roller_a6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel0_roller_a7" pos="0.0155563 -0.0155563 -0.0075" quat="0.653281 -0.653281 0.270598 -0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel0_roller_a7_hinge" class="roller"/>
          <geom name="m0002_wheel0_roller_a7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel0_roller_b0" pos="0.0203253 0.00841904 0.0075" quat="0.69352 -0.69352 -0.13795 0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel0_roller_b0_hinge" class="roller"/>
          <geom name="m0002_wheel0_roller_b0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel0_roller_b1" pos="0.00841904 0.0203253 0.0075" quat="0.587938 -0.587938 -0.392847 0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel0_roller_b1_hinge" class="roller"/>
          <geom name="m0002_wheel0_roller_b1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel0_roller_b2" pos="-0.00841904 0.0203253 0.0075" quat="0.392847 -0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel0_roller_b2_hinge" class="roller"/>
          <geom name="m0002_wheel0_roller_b2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel0_roller_b3" pos="-0.0203253 0.00841904 0.0075" quat="0.13795 -0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel0_roller_b3_hinge" class="roller"/>
          <geom name="m0002_wheel0_roller_b3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel0_roller_b4" pos="-0.0203253 -0.00841904 0.0075" quat="-0.13795 0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel0_roller_b4_hinge" class="roller"/>
          <geom name="m0002_wheel0_roller_b4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel0_roller_b5" pos="-0.00841904 -0.0203253 0.0075" quat="-0.392847 0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel0_roller_b5_hinge" class="roller"/>
          <geom name="m0002_wheel0_roller_b5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel0_roller_b6" pos="0.00841904 -0.0203253 0.0075" quat="0.587938 -0.587938 0.392847 -0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel0_roller_b6_hinge" class="roller"/>
          <geom name="m0002_wheel0_roller_b6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel0_roller_b7" pos="0.0203253 -0.00841904 0.0075" quat="0.69352 -0.69352 0.13795 -0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel0_roller_b7_hinge" class="roller"/>
          <geom name="m0002_wheel0_roller_b7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
      </body>
      <body name="m0002_wheel1_hub" pos="-0.12 0 0.05" quat="0 0.707107 0 0.707107">
        <inertial pos="0 0 0" mass="0.05" diaginertia="1.65398e-05 1.65398e-05 2.75664e-05"/>
        <joint name="m0002_wheel1_axle" class="axle"/>
        <geom name="m0002_wheel1_hub_visual" class="visual" size="0.0176 0.015" type="cylinder" rgba="0.2 0.2 0.25 1"/>
        <body name="m0002_wheel1_roller_a0" pos="0.022 0 -0.0075" quat="0.707107 -0.707107 0 0">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel1_roller_a0_hinge" class="roller"/>
          <geom name="m0002_wheel1_roller_a0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel1_roller_a1" pos="0.0155563 0.0155563 -0.0075" quat="0.653281 -0.653281 -0.270598 0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel1_roller_a1_hinge" class="roller"/>
          <geom name="m0002_wheel1_roller_a1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel1_roller_a2" pos="0 0.022 -0.0075" quat="0.5 -0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel1_roller_a2_hinge" class="roller"/>
          <geom name="m0002_wheel1_roller_a2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel1_roller_a3" pos="-0.0155563 0.0155563 -0.0075" quat="0.270598 -0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel1_roller_a3_hinge" class="roller"/>
          <geom name="m0002_wheel1_roller_a3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel1_roller_a4" pos="-0.022 0 -0.0075" quat="0 0 -0.707107 0.707107">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel1_roller_a4_hinge" class="roller"/>
          <geom name="m0002_wheel1_roller_a4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel1_roller_a5" pos="-0.0155563 -0.0155563 -0.0075" quat="-0.270598 0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel1_roller_a5_hinge" class="roller"/>
          <geom name="m0002_wheel1_roller_a5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel1_roller_a6" pos="0 -0.022 -0.0075" quat="-0.5 0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel1_roller_a6_hinge" class="roller"/>
          <geom name="m0002_wheel1_roller_a6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel1_roller_a7" pos="0.0155563 -0.0155563 -0.0075" quat="0.653281 -0.653281 0.270598 -0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel1_roller_a7_hinge" class="roller"/>
          <geom name="m0002_wheel1_roller_a7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel1_roller_b0" pos="0.0203253 0.00841904 0.0075" quat="0.69352 -0.69352 -0.13795 0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel1_roller_b0_hinge" class="roller"/>
          <geom name="m0002_wheel1_roller_b0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel1_roller_b1" pos="0.00841904 0.0203253 0.0075" quat="0.587938 -0.587938 -0.392847 0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel1_roller_b1_hinge" class="roller"/>
          <geom name="m0002_wheel1_roller_b1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel1_roller_b2" pos="-0.00841904 0.0203253 0.0075" quat="0.392847 -0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel1_roller_b2_hinge" class="roller"/>
          <geom name="m0002_wheel1_roller_b2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel1_roller_b3" pos="-0.0203253 0.00841904 0.0075" quat="0.13795 -0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel1_roller_b3_hinge" class="roller"/>
          <geom name="m0002_wheel1_roller_b3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel1_roller_b4" pos="-0.0203253 -0.00841904 0.0075" quat="-0.13795 0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel1_roller_b4_hinge" class="roller"/>
          <geom name="m0002_wheel1_roller_b4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel1_roller_b5" pos="-0.00841904 -0.0203253 0.0075" quat="-0.392847 0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel1_roller_b5_hinge" class="roller"/>
          <geom name="m0002_wheel1_roller_b5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel1_roller_b6" pos="0.00841904 -0.0203253 0.0075" quat="0.587938 -0.587938 0.392847 -0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel1_roller_b6_hinge" class="roller"/>
          <geom name="m0002_wheel1_roller_b6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel1_roller_b7" pos="0.0203253 -0.00841904 0.0075" quat="0.69352 -0.69352 0.13795 -0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel1_roller_b7_hinge" class="roller"/>
          <geom name="m0002_wheel1_roller_b7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
      </body>
      <body name="m0002_wheel2_hub" pos="0.06 -0.103923 0.05" quat="0.612372 -0.353553 -0.612372 -0.353553">
        <inertial pos="0 0 0" mass="0.05" diaginertia="1.65398e-05 1.65398e-05 2.75664e-05"/>
        <joint name="m0002_wheel2_axle" class="axle"/>
        <geom name="m0002_wheel2_hub_visual" class="visual" size="0.0176 0.015" type="cylinder" rgba="0.2 0.2 0.25 1"/>
        <body name="m0002_wheel2_roller_a0" pos="0.022 0 -0.0075" quat="0.707107 -0.707107 0 0">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel2_roller_a0_hinge" class="roller"/>
          <geom name="m0002_wheel2_roller_a0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel2_roller_a1" pos="0.0155563 0.0155563 -0.0075" quat="0.653281 -0.653281 -0.270598 0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel2_roller_a1_hinge" class="roller"/>
          <geom name="m0002_wheel2_roller_a1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel2_roller_a2" pos="0 0.022 -0.0075" quat="0.5 -0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel2_roller_a2_hinge" class="roller"/>
          <geom name="m0002_wheel2_roller_a2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel2_roller_a3" pos="-0.0155563 0.0155563 -0.0075" quat="0.270598 -0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel2_roller_a3_hinge" class="roller"/>
          <geom name="m0002_wheel2_roller_a3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel2_roller_a4" pos="-0.022 0 -0.0075" quat="0 0 -0.707107 0.707107">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel2_roller_a4_hinge" class="roller"/>
          <geom name="m0002_wheel2_roller_a4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel2_roller_a5" pos="-0.0155563 -0.0155563 -0.0075" quat="-0.270598 0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel2_roller_a5_hinge" class="roller"/>
          <geom name="m0002_wheel2_roller_a5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel2_roller_a6" pos="0 -0.022 -0.0075" quat="-0.5 0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel2_roller_a6_hinge" class="roller"/>
          <geom name="m0002_wheel2_roller_a6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel2_roller_a7" pos="0.0155563 -0.0155563 -0.0075" quat="0.653281 -0.653281 0.270598 -0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel2_roller_a7_hinge" class="roller"/>
          <geom name="m0002_wheel2_roller_a7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0002_wheel2_roller_b0" pos="0.0203253 0.00841904 0.0075" quat="0.69352 -0.69352 -0.13795 0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel2_roller_b0_hinge" class="roller"/>
          <geom name="m0002_wheel2_roller_b0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel2_roller_b1" pos="0.00841904 0.0203253 0.0075" quat="0.587938 -0.587938 -0.392847 0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel2_roller_b1_hinge" class="roller"/>
          <geom name="m0002_wheel2_roller_b1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel2_roller_b2" pos="-0.00841904 0.0203253 0.0075" quat="0.392847 -0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel2_roller_b2_hinge" class="roller"/>
          <geom name="m0002_wheel2_roller_b2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel2_roller_b3" pos="-0.0203253 0.00841904 0.0075" quat="0.13795 -0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel2_roller_b3_hinge" class="roller"/>
          <geom name="m0002_wheel2_roller_b3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel2_roller_b4" pos="-0.0203253 -0.00841904 0.0075" quat="-0.13795 0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel2_roller_b4_hinge" class="roller"/>
          <geom name="m0002_wheel2_roller_b4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel2_roller_b5" pos="-0.00841904 -0.0203253 0.0075" quat="-0.392847 0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel2_roller_b5_hinge" class="roller"/>
          <geom name="m0002_wheel2_roller_b5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel2_roller_b6" pos="0.00841904 -0.0203253 0.0075" quat="0.587938 -0.587938 0.392847 -0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel2_roller_b6_hinge" class="roller"/>
          <geom name="m0002_wheel2_roller_b6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0002_wheel2_roller_b7" pos="0.0203253 -0.00841904 0.0075" quat="0.69352 -0.69352 0.13795 -0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0002_wheel2_roller_b7_hinge" class="roller"/>
          <geom name="m0002_wheel2_roller_b7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
      </body>
    </frame>
    <frame pos="0.54 0.311769 0">
      <geom name="m0003_chassis_visual" class="visual" quat="1 0 0 0" type="mesh" rgba="0.55 0.57 0.6 1" mesh="chassis"/>
      <body name="m0003_wheel0_hub" pos="0.06 0.103923 0.05" quat="0.612372 0.353553 -0.612372 0.353553">
        <inertial pos="0 0 0" mass="0.05" diaginertia="1.65398e-05 1.65398e-05 2.75664e-05"/>
        <joint name="m0003_wheel0_axle" class="axle"/>
        <geom name="m0003_wheel0_hub_visual" class="visual" size="0.0176 0.015" type="cylinder" rgba="0.2 0.2 0.25 1"/>
        <body name="m0003_wheel0_roller_a0" pos="0.022 0 -0.0075" quat="0.707107 -0.707107 0 0">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel0_roller_a0_hinge" class="roller"/>
          <geom name="m0003_wheel0_roller_a0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel0_roller_a1" pos="0.0155563 0.0155563 -0.0075" quat="0.653281 -0.653281 -0.270598 0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel0_roller_a1_hinge" class="roller"/>
          <geom name="m0003_wheel0_roller_a1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel0_roller_a2" pos="0 0.022 -0.0075" quat="0.5 -0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel0_roller_a2_hinge" class="roller"/>
          <geom name="m0003_wheel0_roller_a2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel0_roller_a3" pos="-0.0155563 0.0155563 -0.0075" quat="0.270598 -0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel0_roller_a3_hinge" class="roller"/>
          <geom name="m0003_wheel0_roller_a3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel0_roller_a4" pos="-0.022 0 -0.0075" quat="0 0 -0.707107 0.707107">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel0_roller_a4_hinge" class="roller"/>
          <geom name="m0003_wheel0_roller_a4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel0_roller_a5" pos="-0.0155563 -0.0155563 -0.0075" quat="-0.270598 0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel0_roller_a5_hinge" class="roller"/>
          <geom name="m0003_wheel0_roller_a5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel0_roller_a6" pos="0 -0.022 -0.0075" quat="-0.5 0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel0_roller_a6_hinge" class="roller"/>
          <geom name="m0003_wheel0_roller_a6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel0_roller_a7" pos="0.0155563 -0.0155563 -0.0075" quat="0.653281 -0.653281 0.270598 -0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel0_roller_a7_hinge" class="roller"/>
          <geom name="m0003_wheel0_roller_a7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel0_roller_b0" pos="0.0203253 0.00841904 0.0075" quat="0.69352 -0.69352 -0.13795 0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel0_roller_b0_hinge" class="roller"/>
          <geom name="m0003_wheel0_roller_b0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel0_roller_b1" pos="0.00841904 0.0203253 0.0075" quat="0.587938 -0.587938 -0.392847 0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel0_roller_b1_hinge" class="roller"/>
          <geom name="m0003_wheel0_roller_b1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel0_roller_b2" pos="-0.00841904 0.0203253 0.0075" quat="0.392847 -0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel0_roller_b2_hinge" class="roller"/>
          <geom name="m0003_wheel0_roller_b2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel0_roller_b3" pos="-0.0203253 0.00841904 0.0075" quat="0.13795 -0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel0_roller_b3_hinge" class="roller"/>
          <geom name="m0003_wheel0_roller_b3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel0_roller_b4" pos="-0.0203253 -0.00841904 0.0075" quat="-0.13795 0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel0_roller_b4_hinge" class="roller"/>
          <geom name="m0003_wheel0_roller_b4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel0_roller_b5" pos="-0.00841904 -0.0203253 0.0075" quat="-0.392847 0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel0_roller_b5_hinge" class="roller"/>
          <geom name="m0003_wheel0_roller_b5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel0_roller_b6" pos="0.00841904 -0.0203253 0.0075" quat="0.587938 -0.587938 0.392847 -0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel0_roller_b6_hinge" class="roller"/>
          <geom name="m0003_wheel0_roller_b6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel0_roller_b7" pos="0.0203253 -0.00841904 0.0075" quat="0.69352 -0.69352 0.13795 -0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel0_roller_b7_hinge" class="roller"/>
          <geom name="m0003_wheel0_roller_b7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
      </body>
      <body name="m0003_wheel1_hub" pos="-0.12 0 0.05" quat="0 0.707107 0 0.707107">
        <inertial pos="0 0 0" mass="0.05" diaginertia="1.65398e-05 1.65398e-05 2.75664e-05"/>
        <joint name="m0003_wheel1_axle" class="axle"/>
        <geom name="m0003_wheel1_hub_visual" class="visual" size="0.0176 0.015" type="cylinder" rgba="0.2 0.2 0.25 1"/>
        <body name="m0003_wheel1_roller_a0" pos="0.022 0 -0.0075" quat="0.707107 -0.707107 0 0">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel1_roller_a0_hinge" class="roller"/>
          <geom name="m0003_wheel1_roller_a0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel1_roller_a1" pos="0.0155563 0.0155563 -0.0075" quat="0.653281 -0.653281 -0.270598 0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel1_roller_a1_hinge" class="roller"/>
          <geom name="m0003_wheel1_roller_a1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel1_roller_a2" pos="0 0.022 -0.0075" quat="0.5 -0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel1_roller_a2_hinge" class="roller"/>
          <geom name="m0003_wheel1_roller_a2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel1_roller_a3" pos="-0.0155563 0.0155563 -0.0075" quat="0.270598 -0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel1_roller_a3_hinge" class="roller"/>
          <geom name="m0003_wheel1_roller_a3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel1_roller_a4" pos="-0.022 0 -0.0075" quat="0 0 -0.707107 0.707107">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel1_roller_a4_hinge" class="roller"/>
          <geom name="m0003_wheel1_roller_a4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel1_roller_a5" pos="-0.0155563 -0.0155563 -0.0075" quat="-0.270598 0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel1_roller_a5_hinge" class="roller"/>
          <geom name="m0003_wheel1_roller_a5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel1_roller_a6" pos="0 -0.022 -0.0075" quat="-0.5 0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel1_roller_a6_hinge" class="roller"/>
          <geom name="m0003_wheel1_roller_a6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel1_roller_a7" pos="0.0155563 -0.0155563 -0.0075" quat="0.653281 -0.653281 0.270598 -0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel1_roller_a7_hinge" class="roller"/>
          <geom name="m0003_wheel1_roller_a7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel1_roller_b0" pos="0.0203253 0.00841904 0.0075" quat="0.69352 -0.69352 -0.13795 0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel1_roller_b0_hinge" class="roller"/>
          <geom name="m0003_wheel1_roller_b0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel1_roller_b1" pos="0.00841904 0.0203253 0.0075" quat="0.587938 -0.587938 -0.392847 0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel1_roller_b1_hinge" class="roller"/>
          <geom name="m0003_wheel1_roller_b1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel1_roller_b2" pos="-0.00841904 0.0203253 0.0075" quat="0.392847 -0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel1_roller_b2_hinge" class="roller"/>
          <geom name="m0003_wheel1_roller_b2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel1_roller_b3" pos="-0.0203253 0.00841904 0.0075" quat="0.13795 -0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel1_roller_b3_hinge" class="roller"/>
          <geom name="m0003_wheel1_roller_b3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel1_roller_b4" pos="-0.0203253 -0.00841904 0.0075" quat="-0.13795 0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel1_roller_b4_hinge" class="roller"/>
          <geom name="m0003_wheel1_roller_b4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel1_roller_b5" pos="-0.00841904 -0.0203253 0.0075" quat="-0.392847 0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel1_roller_b5_hinge" class="roller"/>
          <geom name="m0003_wheel1_roller_b5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel1_roller_b6" pos="0.00841904 -0.0203253 0.0075" quat="0.587938 -0.587938 0.392847 -0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel1_roller_b6_hinge" class="roller"/>
          <geom name="m0003_wheel1_roller_b6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel1_roller_b7" pos="0.0203253 -0.00841904 0.0075" quat="0.69352 -0.69352 0.13795 -0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel1_roller_b7_hinge" class="roller"/>
          <geom name="m0003_wheel1_roller_b7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
      </body>
      <body name="m0003_wheel2_hub" pos="0.06 -0.103923 0.05" quat="0.612372 -0.353553 -0.612372 -0.353553">
        <inertial pos="0 0 0" mass="0.05" diaginertia="1.65398e-05 1.65398e-05 2.75664e-05"/>
        <joint name="m0003_wheel2_axle" class="axle"/>
        <geom name="m0003_wheel2_hub_visual" class="visual" size="0.0176 0.015" type="cylinder" rgba="0.2 0.2 0.25 1"/>
        <body name="m0003_wheel2_roller_a0" pos="0.022 0 -0.0075" quat="0.707107 -0.707107 0 0">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel2_roller_a0_hinge" class="roller"/>
          <geom name="m0003_wheel2_roller_a0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel2_roller_a1" pos="0.0155563 0.0155563 -0.0075" quat="0.653281 -0.653281 -0.270598 0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel2_roller_a1_hinge" class="roller"/>
          <geom name="m0003_wheel2_roller_a1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel2_roller_a2" pos="0 0.022 -0.0075" quat="0.5 -0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel2_roller_a2_hinge" class="roller"/>
          <geom name="m0003_wheel2_roller_a2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel2_roller_a3" pos="-0.0155563 0.0155563 -0.0075" quat="0.270598 -0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel2_roller_a3_hinge" class="roller"/>
          <geom name="m0003_wheel2_roller_a3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel2_roller_a4" pos="-0.022 0 -0.0075" quat="0 0 -0.707107 0.707107">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel2_roller_a4_hinge" class="roller"/>
          <geom name="m0003_wheel2_roller_a4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel2_roller_a5" pos="-0.0155563 -0.0155563 -0.0075" quat="-0.270598 0.270598 -0.653281 0.653281">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel2_roller_a5_hinge" class="roller"/>
          <geom name="m0003_wheel2_roller_a5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel2_roller_a6" pos="0 -0.022 -0.0075" quat="-0.5 0.5 -0.5 0.5">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel2_roller_a6_hinge" class="roller"/>
          <geom name="m0003_wheel2_roller_a6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel2_roller_a7" pos="0.0155563 -0.0155563 -0.0075" quat="0.653281 -0.653281 0.270598 -0.270598">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel2_roller_a7_hinge" class="roller"/>
          <geom name="m0003_wheel2_roller_a7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.9 0.45 0.1 1"/>
        </body>
        <body name="m0003_wheel2_roller_b0" pos="0.0203253 0.00841904 0.0075" quat="0.69352 -0.69352 -0.13795 0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel2_roller_b0_hinge" class="roller"/>
          <geom name="m0003_wheel2_roller_b0_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel2_roller_b1" pos="0.00841904 0.0203253 0.0075" quat="0.587938 -0.587938 -0.392847 0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel2_roller_b1_hinge" class="roller"/>
          <geom name="m0003_wheel2_roller_b1_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel2_roller_b2" pos="-0.00841904 0.0203253 0.0075" quat="0.392847 -0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel2_roller_b2_hinge" class="roller"/>
          <geom name="m0003_wheel2_roller_b2_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel2_roller_b3" pos="-0.0203253 0.00841904 0.0075" quat="0.13795 -0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel2_roller_b3_hinge" class="roller"/>
          <geom name="m0003_wheel2_roller_b3_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel2_roller_b4" pos="-0.0203253 -0.00841904 0.0075" quat="-0.13795 0.13795 -0.69352 0.69352">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel2_roller_b4_hinge" class="roller"/>
          <geom name="m0003_wheel2_roller_b4_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel2_roller_b5" pos="-0.00841904 -0.0203253 0.0075" quat="-0.392847 0.392847 -0.587938 0.587938">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel2_roller_b5_hinge" class="roller"/>
          <geom name="m0003_wheel2_roller_b5_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel2_roller_b6" pos="0.00841904 -0.0203253 0.0075" quat="0.587938 -0.587938 0.392847 -0.392847">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel2_roller_b6_hinge" class="roller"/>
          <geom name="m0003_wheel2_roller_b6_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
        <body name="m0003_wheel2_roller_b7" pos="0.0203253 -0.00841904 0.0075" quat="0.69352 -0.69352 0.13795 -0.13795">
          <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08"/>
          <joint name="m0003_wheel2_roller_b7_hinge" class="roller"/>
          <geom name="m0003_wheel2_roller_b7_geom" class="roller" size="0.008 0.008 0.0154919" type="ellipsoid" rgba="0.95 0.6 0.2 1"/>
        </body>
      </body>
    </frame>
  </worldbody>

  <actuator>
    <general name="m0000_wheel0_motor" joint="m0000_wheel0_axle" actlimited="false" dyntype="dcmotor" actearly="true" actdim="1" gaintype="dcmotor" biastype="dcmotor" gainprm="0.001 0.0561249"/>
    <general name="m0000_wheel1_motor" joint="m0000_wheel1_axle" actlimited="false" dyntype="dcmotor" actearly="true" actdim="1" gaintype="dcmotor" biastype="dcmotor" gainprm="0.001 0.0561249"/>
    <general name="m0000_wheel2_motor" joint="m0000_wheel2_axle" actlimited="false" dyntype="dcmotor" actearly="true" actdim="1" gaintype="dcmotor" biastype="dcmotor" gainprm="0.001 0.0561249"/>
    <general name="m0001_wheel0_motor" joint="m0001_wheel0_axle" actlimited="false" dyntype="dcmotor" actearly="true" actdim="1" gaintype="dcmotor" biastype="dcmotor" gainprm="0.001 0.0561249"/>
    <general name="m0001_wheel1_motor" joint="m0001_wheel1_axle" actlimited="false" dyntype="dcmotor" actearly="true" actdim="1" gaintype="dcmotor" biastype="dcmotor" gainprm="0.001 0.0561249"/>
    <general name="m0001_wheel2_motor" joint="m0001_wheel2_axle" actlimited="false" dyntype="dcmotor" actearly="true" actdim="1" gaintype="dcmotor" biastype="dcmotor" gainprm="0.001 0.0561249"/>
    <general name="m0002_wheel0_motor" joint="m0002_wheel0_axle" actlimited="false" dyntype="dcmotor" actearly="true" actdim="1" gaintype="dcmotor" biastype="dcmotor" gainprm="0.001 0.0561249"/>
    <general name="m0002_wheel1_motor" joint="m0002_wheel1_axle" actlimited="false" dyntype="dcmotor" actearly="true" actdim="1" gaintype="dcmotor" biastype="dcmotor" gainprm="0.001 0.0561249"/>
    <general name="m0002_wheel2_motor" joint="m0002_wheel2_axle" actlimited="false" dyntype="dcmotor" actearly="true" actdim="1" gaintype="dcmotor" biastype="dcmotor" gainprm="0.001 0.0561249"/>
    <general name="m0003_wheel0_motor" joint="m0003_wheel0_axle" actlimited="false" dyntype="dcmotor" actearly="true" actdim="1" gaintype="dcmotor" biastype="dcmotor" gainprm="0.001 0.0561249"/>
    <general name="m0003_wheel1_motor" joint="m0003_wheel1_axle" actlimited="false" dyntype="dcmotor" actearly="true" actdim="1" gaintype="dcmotor" biastype="dcmotor" gainprm="0.001 0.0561249"/>
    <general name="m0003_wheel2_motor" joint="m0003_wheel2_axle" actlimited="false" dyntype="dcmotor" actearly="true" actdim="1" gaintype="dcmotor" biastype="dcmotor" gainprm="0.001 0.0561249"/>
  </actuator>
</mujoco>
