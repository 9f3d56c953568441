<?xml version="1.0"?>
<!--
  mav85: the thesis's 85 g micro UAV, as a JSBSim model.
  ASSUMED, NOT IDENTIFIED: every coefficient below is a plausible value for a 0.45 m span,
  0.045 m^2 wing micro UAV in the style of Beard & McLain's models; see README.md for the
  source or assumption of each number. Axes: structural frame, x aft, y right, z up (metres).
-->
<fdm_config name="mav85" version="2.0" release="ALPHA">
  <fileheader>
    <author>cosim</author>
    <description>85 g micro UAV (assumed coefficients, see README.md)</description>
  </fileheader>

  <metrics>
    <wingarea unit="M2"> 0.045 </wingarea>
    <wingspan unit="M"> 0.45 </wingspan>
    <chord unit="M"> 0.10 </chord>
    <location name="AERORP" unit="M"> <x> 0.0 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
    <location name="EYEPOINT" unit="M"> <x> 0.0 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
    <location name="VRP" unit="M"> <x> 0.0 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
  </metrics>

  <mass_balance>
    <ixx unit="KG*M2"> 6.0e-4 </ixx>
    <iyy unit="KG*M2"> 5.0e-4 </iyy>
    <izz unit="KG*M2"> 1.05e-3 </izz>
    <ixz unit="KG*M2"> 0.0 </ixz>
    <emptywt unit="KG"> 0.085 </emptywt>
    <location name="CG" unit="M"> <x> 0.0 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
  </mass_balance>

  <ground_reactions>
    <!-- Skid points only so JSBSim accepts the model; cosim never lands the aircraft. -->
    <contact type="STRUCTURE" name="nose">
      <location unit="M"> <x> -0.13 </x> <y> 0.0 </y> <z> -0.03 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 200 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 5 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="tail">
      <location unit="M"> <x> 0.25 </x> <y> 0.0 </y> <z> -0.02 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 200 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 5 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="left wingtip">
      <location unit="M"> <x> 0.0 </x> <y> -0.225 </y> <z> 0.0 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 200 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 5 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="right wingtip">
      <location unit="M"> <x> 0.0 </x> <y> 0.225 </y> <z> 0.0 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 200 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 5 </damping_coeff>
    </contact>
  </ground_reactions>

  <propulsion>
    <engine file="mav85_motor">
      <location unit="M"> <x> -0.12 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
      <orient unit="DEG"> <roll> 0.0 </roll> <pitch> 0.0 </pitch> <yaw> 0.0 </yaw> </orient>
      <thruster file="apc_5x4">
        <location unit="M"> <x> -0.13 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
        <orient unit="DEG"> <roll> 0.0 </roll> <pitch> 0.0 </pitch> <yaw> 0.0 </yaw> </orient>
        <sense> 1 </sense>
        <p_factor> 0.0 </p_factor>
      </thruster>
    </engine>
  </propulsion>

  <system file="cosim_autopilot"/>

  <flight_control name="mav85 servos">
    <!-- ASSUMED servos (see README.md, "Actuators"): a 9 g micro servo class, first-order
         lag 25 ms (lag 40 rad/s, Tustin in JSBSim) and 0.10 s/60 deg (10.47 rad/s) slew;
         ESC and motor command lag 20 ms (a 50 Hz PWM frame). The propeller's own spin-up
         lag comes from the motor model. -->
    <channel name="surfaces">
      <pure_gain name="fcs/elevator-servo-cmd-rad">
        <input>fcs/elevator-cmd-norm</input>
        <gain> 0.4363 </gain>
      </pure_gain>
      <actuator name="fcs/elevator-pos-rad">
        <input>fcs/elevator-servo-cmd-rad</input>
        <lag> 40.0 </lag>
        <rate_limit> 10.47 </rate_limit>
        <clipto> <min> -0.4363 </min> <max> 0.4363 </max> </clipto>
      </actuator>
      <pure_gain name="fcs/aileron-servo-cmd-rad">
        <input>fcs/aileron-cmd-norm</input>
        <gain> 0.4363 </gain>
      </pure_gain>
      <actuator name="fcs/aileron-pos-rad">
        <input>fcs/aileron-servo-cmd-rad</input>
        <lag> 40.0 </lag>
        <rate_limit> 10.47 </rate_limit>
        <clipto> <min> -0.4363 </min> <max> 0.4363 </max> </clipto>
      </actuator>
      <pure_gain name="fcs/rudder-servo-cmd-rad">
        <input>fcs/rudder-cmd-norm</input>
        <gain> 0.4363 </gain>
      </pure_gain>
      <actuator name="fcs/rudder-pos-rad">
        <input>fcs/rudder-servo-cmd-rad</input>
        <lag> 40.0 </lag>
        <rate_limit> 10.47 </rate_limit>
        <clipto> <min> -0.4363 </min> <max> 0.4363 </max> </clipto>
      </actuator>
    </channel>
    <channel name="throttle">
      <actuator name="fcs/throttle-pos-norm">
        <input>fcs/throttle-cmd-norm</input>
        <lag> 50.0 </lag>
        <clipto> <min> 0.0 </min> <max> 1.0 </max> </clipto>
      </actuator>
    </channel>
  </flight_control>

  <aerodynamics>
    <axis name="LIFT">
      <function name="aero/lift_alpha">
        <description>CL(alpha): CL0 0.05, CLalpha 4.0 /rad, CLmax 1.0, post-stall table</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <table>
            <independentVar lookup="row">aero/alpha-rad</independentVar>
            <tableData>
             -0.5000  -0.6500
             -0.3000  -0.7000
             -0.2000  -0.7500
             -0.1500  -0.5500
             -0.1000  -0.3500
             -0.0500  -0.1500
              0.0000   0.0500
              0.0250   0.1500
              0.0500   0.2500
              0.0750   0.3500
              0.1000   0.4500
              0.1250   0.5500
              0.1500   0.6500
              0.1750   0.7500
              0.2000   0.8500
              0.2375   1.0000
              0.2775   0.8000
              0.3500   0.7200
              0.5000   0.8000
              0.8000   0.9000
              1.2000   0.6000
              1.5708   0.0000
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/lift_q">
        <description>CLq 4.0 per unit q c/(2V)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/ci2vel</property>
          <property>velocities/q-aero-rad_sec</property>
          <value>4.0</value>
        </product>
      </function>
      <function name="aero/lift_de">
        <description>CLde 0.30 /rad</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>fcs/elevator-pos-rad</property>
          <value>0.3</value>
        </product>
      </function>
    </axis>

    <axis name="DRAG">
      <function name="aero/drag_alpha">
        <description>CD(alpha) = 0.030 + 0.088 CL^2 (+ flat plate past stall)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <table>
            <independentVar lookup="row">aero/alpha-rad</independentVar>
            <tableData>
             -0.5000   0.3430
             -0.3000   0.1779
             -0.2000   0.0795
             -0.1500   0.0566
             -0.1000   0.0408
             -0.0500   0.0320
              0.0000   0.0302
              0.0250   0.0320
              0.0500   0.0355
              0.0750   0.0408
              0.1000   0.0478
              0.1250   0.0566
              0.1500   0.0672
              0.1750   0.0795
              0.2000   0.0936
              0.2375   0.1180
              0.2775   0.1764
              0.3500   0.2167
              0.5000   0.3621
              0.8000   0.7188
              1.2000   1.1041
              1.5708   1.2300
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/drag_beta">
        <description>CDbeta2 0.3 /rad^2: drag of sideslip</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/beta-rad</property>
          <property>aero/beta-rad</property>
          <value>0.3</value>
        </product>
      </function>
    </axis>

    <axis name="SIDE">
      <function name="aero/side_beta">
        <description>CYbeta -0.30 /rad</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/beta-rad</property>
          <value>-0.3</value>
        </product>
      </function>
      <function name="aero/side_r">
        <description>CYr 0.10 per unit r b/(2V)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/bi2vel</property>
          <property>velocities/r-aero-rad_sec</property>
          <value>0.1</value>
        </product>
      </function>
      <function name="aero/side_dr">
        <description>CYdr 0.08 /rad</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>fcs/rudder-pos-rad</property>
          <value>0.08</value>
        </product>
      </function>
    </axis>

    <axis name="ROLL">
      <function name="aero/roll_beta">
        <description>Clbeta -0.05 /rad (dihedral)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/beta-rad</property>
          <value>-0.05</value>
        </product>
      </function>
      <function name="aero/roll_p">
        <description>Clp -0.40 per unit p b/(2V)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/p-aero-rad_sec</property>
          <value>-0.4</value>
        </product>
      </function>
      <function name="aero/roll_r">
        <description>Clr 0.10 per unit r b/(2V)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/r-aero-rad_sec</property>
          <value>0.1</value>
        </product>
      </function>
      <function name="aero/roll_da">
        <description>Clda 0.15 /rad</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>fcs/aileron-pos-rad</property>
          <value>0.15</value>
        </product>
      </function>
      <function name="aero/roll_dr">
        <description>Cldr 0.005 /rad</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>fcs/rudder-pos-rad</property>
          <value>0.005</value>
        </product>
      </function>
    </axis>

    <axis name="PITCH">
      <function name="aero/pitch_0">
        <description>Cm0 0.02</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <value>0.02</value>
        </product>
      </function>
      <function name="aero/pitch_alpha">
        <description>Cmalpha -0.50 /rad</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>aero/alpha-rad</property>
          <value>-0.5</value>
        </product>
      </function>
      <function name="aero/pitch_q">
        <description>Cmq -6.0 per unit q c/(2V)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>aero/ci2vel</property>
          <property>velocities/q-aero-rad_sec</property>
          <value>-6.0</value>
        </product>
      </function>
      <function name="aero/pitch_de">
        <description>Cmde -0.50 /rad</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>fcs/elevator-pos-rad</property>
          <value>-0.5</value>
        </product>
      </function>
    </axis>

    <axis name="YAW">
      <function name="aero/yaw_beta">
        <description>Cnbeta 0.06 /rad</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/beta-rad</property>
          <value>0.06</value>
        </product>
      </function>
      <function name="aero/yaw_p">
        <description>Cnp -0.03 per unit p b/(2V)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/p-aero-rad_sec</property>
          <value>-0.03</value>
        </product>
      </function>
      <function name="aero/yaw_r">
        <description>Cnr -0.10 per unit r b/(2V)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/r-aero-rad_sec</property>
          <value>-0.1</value>
        </product>
      </function>
      <function name="aero/yaw_da">
        <description>Cnda -0.005 /rad (adverse yaw)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>fcs/aileron-pos-rad</property>
          <value>-0.005</value>
        </product>
      </function>
      <function name="aero/yaw_dr">
        <description>Cndr -0.05 /rad</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>fcs/rudder-pos-rad</property>
          <value>-0.05</value>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
