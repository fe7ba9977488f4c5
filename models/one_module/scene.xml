<mujoco model="omnitwin_floor">
  <compiler angle="radian" meshdir="assets" />
  <option timestep="0.001" impratio="10" integrator="discrete" cone="elliptic" />
  <size memory="67225968" />
  <default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" />
    </default>
    <default class="collision">
      <geom friction="0.8" solref="0.004" />
      <default class="roller">
        <joint damping="2e-05" />
        <geom contype="2" conaffinity="0" />
      </default>
      <default class="package">
        <geom conaffinity="7" />
      </default>
      <default class="obstacle">
        <geom contype="4" conaffinity="0" />
      </default>
    </default>
    <default class="axle">
      <joint damping="0.3" />
    </default>
  </default>
  <asset>
    <mesh name="chassis" file="chassis.obj" />
  </asset>
  <worldbody>
    <geom name="ground_visual" class="visual" size="0.55 0.55 0.1" pos="0.05 0.05 0" type="plane" rgba="0.3 0.3 0.32 1" />
    <light name="sun" pos="0.05 0.05 8" type="directional" />
    <geom name="m0000_chassis_visual" class="visual" type="mesh" rgba="0.55 0.57 0.6 1" mesh="chassis" />
    <body name="m0000_wheel0_hub" pos="0.06000000000000001 0.10392304845413262 0.05" quat="0.6123724356957945 0.3535533905932738 -0.6123724356957946 0.3535533905932738">
      <inertial pos="0 0 0" mass="0.05" diaginertia="1.6539840000000003e-05 1.6539840000000003e-05 2.7566400000000004e-05" />
      <joint name="m0000_wheel0_axle" class="axle" />
      <geom name="m0000_wheel0_hub_visual" class="visual" size="0.0176 0.015" type="cylinder" rgba="0.2 0.2 0.25 1" />
      <body name="m0000_wheel0_roller_a0" pos="0.022 0 -0.0075" quat="0.7071067811865476 -0.7071067811865475 -0 0">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel0_roller_a0_hinge" class="roller" />
        <geom name="m0000_wheel0_roller_a0_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel0_roller_a1" pos="0.015556349186104046 0.015556349186104042 -0.0075" quat="0.6532814824381883 -0.6532814824381882 -0.27059805007309845 0.27059805007309845">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel0_roller_a1_hinge" class="roller" />
        <geom name="m0000_wheel0_roller_a1_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel0_roller_a2" pos="1.3471114790620884e-18 0.022 -0.0075" quat="0.5 -0.5 -0.5 0.5">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel0_roller_a2_hinge" class="roller" />
        <geom name="m0000_wheel0_roller_a2_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel0_roller_a3" pos="-0.015556349186104042 0.015556349186104046 -0.0075" quat="0.2705980500730985 -0.2705980500730985 -0.6532814824381882 0.6532814824381883">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel0_roller_a3_hinge" class="roller" />
        <geom name="m0000_wheel0_roller_a3_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel0_roller_a4" pos="-0.022 2.694222958124177e-18 -0.0075" quat="4.3297802811774664e-17 -4.3297802811774664e-17 -0.7071067811865475 0.7071067811865476">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel0_roller_a4_hinge" class="roller" />
        <geom name="m0000_wheel0_roller_a4_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel0_roller_a5" pos="-0.015556349186104048 -0.015556349186104042 -0.0075" quat="-0.27059805007309845 0.27059805007309845 -0.6532814824381883 0.6532814824381883">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel0_roller_a5_hinge" class="roller" />
        <geom name="m0000_wheel0_roller_a5_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel0_roller_a6" pos="-4.041334437186265e-18 -0.022 -0.0075" quat="-0.5 0.5 -0.5000000000000001 0.5">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel0_roller_a6_hinge" class="roller" />
        <geom name="m0000_wheel0_roller_a6_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel0_roller_a7" pos="0.01555634918610404 -0.015556349186104048 -0.0075" quat="0.6532814824381883 -0.6532814824381882 0.27059805007309856 -0.27059805007309856">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel0_roller_a7_hinge" class="roller" />
        <geom name="m0000_wheel0_roller_a7_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel0_roller_b0" pos="0.020325349715248308 0.008419035512031974 0.0075" quat="0.6935199226610738 -0.6935199226610737 -0.1379496896414715 0.1379496896414715">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel0_roller_b0_hinge" class="roller" />
        <geom name="m0000_wheel0_roller_b0_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel0_roller_b1" pos="0.008419035512031976 0.020325349715248308 0.0075" quat="0.5879378012096794 -0.5879378012096793 -0.39284747919355106 0.39284747919355106">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel0_roller_b1_hinge" class="roller" />
        <geom name="m0000_wheel0_roller_b1_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel0_roller_b2" pos="-0.008419035512031974 0.020325349715248308 0.0075" quat="0.3928474791935511 -0.3928474791935511 -0.5879378012096793 0.5879378012096793">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel0_roller_b2_hinge" class="roller" />
        <geom name="m0000_wheel0_roller_b2_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel0_roller_b3" pos="-0.020325349715248308 0.008419035512031978 0.0075" quat="0.13794968964147156 -0.13794968964147156 -0.6935199226610737 0.6935199226610738">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel0_roller_b3_hinge" class="roller" />
        <geom name="m0000_wheel0_roller_b3_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel0_roller_b4" pos="-0.020325349715248308 -0.008419035512031972 0.0075" quat="-0.13794968964147147 0.13794968964147147 -0.6935199226610738 0.6935199226610738">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel0_roller_b4_hinge" class="roller" />
        <geom name="m0000_wheel0_roller_b4_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel0_roller_b5" pos="-0.008419035512031986 -0.0203253497152483 0.0075" quat="-0.39284747919355095 0.39284747919355095 -0.5879378012096795 0.5879378012096794">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel0_roller_b5_hinge" class="roller" />
        <geom name="m0000_wheel0_roller_b5_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel0_roller_b6" pos="0.00841903551203198 -0.020325349715248305 0.0075" quat="0.5879378012096794 -0.5879378012096793 0.392847479193551 -0.392847479193551">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel0_roller_b6_hinge" class="roller" />
        <geom name="m0000_wheel0_roller_b6_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel0_roller_b7" pos="0.0203253497152483 -0.008419035512031988 0.0075" quat="0.6935199226610737 -0.6935199226610738 0.13794968964147175 -0.13794968964147175">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel0_roller_b7_hinge" class="roller" />
        <geom name="m0000_wheel0_roller_b7_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
    </body>
    <body name="m0000_wheel1_hub" pos="-0.12 1.4695761589768237e-17 0.05" quat="4.3297802811774664e-17 0.7071067811865475 -4.3297802811774664e-17 0.7071067811865476">
      <inertial pos="0 0 0" mass="0.05" diaginertia="1.6539840000000003e-05 1.6539840000000003e-05 2.7566400000000004e-05" />
      <joint name="m0000_wheel1_axle" class="axle" />
      <geom name="m0000_wheel1_hub_visual" class="visual" size="0.0176 0.015" type="cylinder" rgba="0.2 0.2 0.25 1" />
      <body name="m0000_wheel1_roller_a0" pos="0.022 0 -0.0075" quat="0.7071067811865476 -0.7071067811865475 -0 0">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel1_roller_a0_hinge" class="roller" />
        <geom name="m0000_wheel1_roller_a0_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel1_roller_a1" pos="0.015556349186104046 0.015556349186104042 -0.0075" quat="0.6532814824381883 -0.6532814824381882 -0.27059805007309845 0.27059805007309845">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel1_roller_a1_hinge" class="roller" />
        <geom name="m0000_wheel1_roller_a1_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel1_roller_a2" pos="1.3471114790620884e-18 0.022 -0.0075" quat="0.5 -0.5 -0.5 0.5">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel1_roller_a2_hinge" class="roller" />
        <geom name="m0000_wheel1_roller_a2_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel1_roller_a3" pos="-0.015556349186104042 0.015556349186104046 -0.0075" quat="0.2705980500730985 -0.2705980500730985 -0.6532814824381882 0.6532814824381883">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel1_roller_a3_hinge" class="roller" />
        <geom name="m0000_wheel1_roller_a3_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel1_roller_a4" pos="-0.022 2.694222958124177e-18 -0.0075" quat="4.3297802811774664e-17 -4.3297802811774664e-17 -0.7071067811865475 0.7071067811865476">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel1_roller_a4_hinge" class="roller" />
        <geom name="m0000_wheel1_roller_a4_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel1_roller_a5" pos="-0.015556349186104048 -0.015556349186104042 -0.0075" quat="-0.27059805007309845 0.27059805007309845 -0.6532814824381883 0.6532814824381883">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel1_roller_a5_hinge" class="roller" />
        <geom name="m0000_wheel1_roller_a5_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel1_roller_a6" pos="-4.041334437186265e-18 -0.022 -0.0075" quat="-0.5 0.5 -0.5000000000000001 0.5">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel1_roller_a6_hinge" class="roller" />
        <geom name="m0000_wheel1_roller_a6_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel1_roller_a7" pos="0.01555634918610404 -0.015556349186104048 -0.0075" quat="0.6532814824381883 -0.6532814824381882 0.27059805007309856 -0.27059805007309856">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel1_roller_a7_hinge" class="roller" />
        <geom name="m0000_wheel1_roller_a7_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel1_roller_b0" pos="0.020325349715248308 0.008419035512031974 0.0075" quat="0.6935199226610738 -0.6935199226610737 -0.1379496896414715 0.1379496896414715">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel1_roller_b0_hinge" class="roller" />
        <geom name="m0000_wheel1_roller_b0_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel1_roller_b1" pos="0.008419035512031976 0.020325349715248308 0.0075" quat="0.5879378012096794 -0.5879378012096793 -0.39284747919355106 0.39284747919355106">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel1_roller_b1_hinge" class="roller" />
        <geom name="m0000_wheel1_roller_b1_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel1_roller_b2" pos="-0.008419035512031974 0.020325349715248308 0.0075" quat="0.3928474791935511 -0.3928474791935511 -0.5879378012096793 0.5879378012096793">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel1_roller_b2_hinge" class="roller" />
        <geom name="m0000_wheel1_roller_b2_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel1_roller_b3" pos="-0.020325349715248308 0.008419035512031978 0.0075" quat="0.13794968964147156 -0.13794968964147156 -0.6935199226610737 0.6935199226610738">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel1_roller_b3_hinge" class="roller" />
        <geom name="m0000_wheel1_roller_b3_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel1_roller_b4" pos="-0.020325349715248308 -0.008419035512031972 0.0075" quat="-0.13794968964147147 0.13794968964147147 -0.6935199226610738 0.6935199226610738">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel1_roller_b4_hinge" class="roller" />
        <geom name="m0000_wheel1_roller_b4_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel1_roller_b5" pos="-0.008419035512031986 -0.0203253497152483 0.0075" quat="-0.39284747919355095 0.39284747919355095 -0.5879378012096795 0.5879378012096794">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel1_roller_b5_hinge" class="roller" />
        <geom name="m0000_wheel1_roller_b5_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel1_roller_b6" pos="0.00841903551203198 -0.020325349715248305 0.0075" quat="0.5879378012096794 -0.5879378012096793 0.392847479193551 -0.392847479193551">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel1_roller_b6_hinge" class="roller" />
        <geom name="m0000_wheel1_roller_b6_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel1_roller_b7" pos="0.0203253497152483 -0.008419035512031988 0.0075" quat="0.6935199226610737 -0.6935199226610738 0.13794968964147175 -0.13794968964147175">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel1_roller_b7_hinge" class="roller" />
        <geom name="m0000_wheel1_roller_b7_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
    </body>
    <body name="m0000_wheel2_hub" pos="0.06000000000000001 -0.10392304845413262 0.05" quat="0.6123724356957945 -0.3535533905932738 -0.6123724356957946 -0.3535533905932738">
      <inertial pos="0 0 0" mass="0.05" diaginertia="1.6539840000000003e-05 1.6539840000000003e-05 2.7566400000000004e-05" />
      <joint name="m0000_wheel2_axle" class="axle" />
      <geom name="m0000_wheel2_hub_visual" class="visual" size="0.0176 0.015" type="cylinder" rgba="0.2 0.2 0.25 1" />
      <body name="m0000_wheel2_roller_a0" pos="0.022 0 -0.0075" quat="0.7071067811865476 -0.7071067811865475 -0 0">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel2_roller_a0_hinge" class="roller" />
        <geom name="m0000_wheel2_roller_a0_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel2_roller_a1" pos="0.015556349186104046 0.015556349186104042 -0.0075" quat="0.6532814824381883 -0.6532814824381882 -0.27059805007309845 0.27059805007309845">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel2_roller_a1_hinge" class="roller" />
        <geom name="m0000_wheel2_roller_a1_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel2_roller_a2" pos="1.3471114790620884e-18 0.022 -0.0075" quat="0.5 -0.5 -0.5 0.5">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel2_roller_a2_hinge" class="roller" />
        <geom name="m0000_wheel2_roller_a2_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel2_roller_a3" pos="-0.015556349186104042 0.015556349186104046 -0.0075" quat="0.2705980500730985 -0.2705980500730985 -0.6532814824381882 0.6532814824381883">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel2_roller_a3_hinge" class="roller" />
        <geom name="m0000_wheel2_roller_a3_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel2_roller_a4" pos="-0.022 2.694222958124177e-18 -0.0075" quat="4.3297802811774664e-17 -4.3297802811774664e-17 -0.7071067811865475 0.7071067811865476">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel2_roller_a4_hinge" class="roller" />
        <geom name="m0000_wheel2_roller_a4_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel2_roller_a5" pos="-0.015556349186104048 -0.015556349186104042 -0.0075" quat="-0.27059805007309845 0.27059805007309845 -0.6532814824381883 0.6532814824381883">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel2_roller_a5_hinge" class="roller" />
        <geom name="m0000_wheel2_roller_a5_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel2_roller_a6" pos="-4.041334437186265e-18 -0.022 -0.0075" quat="-0.5 0.5 -0.5000000000000001 0.5">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel2_roller_a6_hinge" class="roller" />
        <geom name="m0000_wheel2_roller_a6_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel2_roller_a7" pos="0.01555634918610404 -0.015556349186104048 -0.0075" quat="0.6532814824381883 -0.6532814824381882 0.27059805007309856 -0.27059805007309856">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel2_roller_a7_hinge" class="roller" />
        <geom name="m0000_wheel2_roller_a7_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.9 0.45 0.1 1" />
      </body>
      <body name="m0000_wheel2_roller_b0" pos="0.020325349715248308 0.008419035512031974 0.0075" quat="0.6935199226610738 -0.6935199226610737 -0.1379496896414715 0.1379496896414715">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel2_roller_b0_hinge" class="roller" />
        <geom name="m0000_wheel2_roller_b0_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel2_roller_b1" pos="0.008419035512031976 0.020325349715248308 0.0075" quat="0.5879378012096794 -0.5879378012096793 -0.39284747919355106 0.39284747919355106">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel2_roller_b1_hinge" class="roller" />
        <geom name="m0000_wheel2_roller_b1_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel2_roller_b2" pos="-0.008419035512031974 0.020325349715248308 0.0075" quat="0.3928474791935511 -0.3928474791935511 -0.5879378012096793 0.5879378012096793">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel2_roller_b2_hinge" class="roller" />
        <geom name="m0000_wheel2_roller_b2_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel2_roller_b3" pos="-0.020325349715248308 0.008419035512031978 0.0075" quat="0.13794968964147156 -0.13794968964147156 -0.6935199226610737 0.6935199226610738">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel2_roller_b3_hinge" class="roller" />
        <geom name="m0000_wheel2_roller_b3_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel2_roller_b4" pos="-0.020325349715248308 -0.008419035512031972 0.0075" quat="-0.13794968964147147 0.13794968964147147 -0.6935199226610738 0.6935199226610738">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel2_roller_b4_hinge" class="roller" />
        <geom name="m0000_wheel2_roller_b4_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel2_roller_b5" pos="-0.008419035512031986 -0.0203253497152483 0.0075" quat="-0.39284747919355095 0.39284747919355095 -0.5879378012096795 0.5879378012096794">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel2_roller_b5_hinge" class="roller" />
        <geom name="m0000_wheel2_roller_b5_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel2_roller_b6" pos="0.00841903551203198 -0.020325349715248305 0.0075" quat="0.5879378012096794 -0.5879378012096793 0.392847479193551 -0.392847479193551">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel2_roller_b6_hinge" class="roller" />
        <geom name="m0000_wheel2_roller_b6_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
      <body name="m0000_wheel2_roller_b7" pos="0.0203253497152483 -0.008419035512031988 0.0075" quat="0.6935199226610737 -0.6935199226610738 0.13794968964147175 -0.13794968964147175">
        <inertial pos="0 0 0" mass="0.002" diaginertia="1.216e-07 1.216e-07 5.12e-08" />
        <joint name="m0000_wheel2_roller_b7_hinge" class="roller" />
        <geom name="m0000_wheel2_roller_b7_geom" class="roller" size="0.008 0.008 0.015491933384829668" type="ellipsoid" rgba="0.95 0.6 0.2 1" />
      </body>
    </body>
  </worldbody>
  <actuator>
    <general name="m0000_wheel0_motor" joint="m0000_wheel0_axle" actlimited="false" dyntype="dcmotor" actearly="true" actdim="1" gaintype="dcmotor" biastype="dcmotor" gainprm="0.001 0.05612486080160912" />
    <general name="m0000_wheel1_motor" joint="m0000_wheel1_axle" actlimited="false" dyntype="dcmotor" actearly="true" actdim="1" gaintype="dcmotor" biastype="dcmotor" gainprm="0.001 0.05612486080160912" />
    <general name="m0000_wheel2_motor" joint="m0000_wheel2_axle" actlimited="false" dyntype="dcmotor" actearly="true" actdim="1" gaintype="dcmotor" biastype="dcmotor" gainprm="0.001 0.05612486080160912" />
  </actuator>
</mujoco>
