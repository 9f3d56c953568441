<?xml version="1.0"?>
<!--
  zagi: a Zagi-type flying wing (1.56 kg, 1.42 m span) for kilometre-scale missions.
  Mass, inertia, geometry and aerodynamic coefficients: Beard & McLain, Small Unmanned
  Aircraft (Princeton, 2012), appendix E, Zagi. Motor and propeller: ASSUMED (see README.md).
  Elevons appear as independent elevator and aileron deflections; there is no rudder.
  Axes: structural frame, x aft, y right, z up (metres).
-->
<fdm_config name="zagi" version="2.0" release="ALPHA">
  <fileheader>
    <author>cosim</author>
    <description>Zagi-type flying wing, Beard and McLain appendix E coefficients</description>
  </fileheader>

  <metrics>
    <wingarea unit="M2"> 0.2589 </wingarea>
    <wingspan unit="M"> 1.4224 </wingspan>
    <chord unit="M"> 0.3302 </chord>
    <location name="AERORP" unit="M"> <x> 0.0 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
    <location name="EYEPOINT" unit="M"> <x> 0.0 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
    <location name="VRP" unit="M"> <x> 0.0 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
  </metrics>

  <mass_balance>
    <ixx unit="KG*M2"> 0.1147 </ixx>
    <iyy unit="KG*M2"> 0.0576 </iyy>
    <izz unit="KG*M2"> 0.1712 </izz>
    <ixz unit="KG*M2"> 0.0015 </ixz>
    <emptywt unit="KG"> 1.56 </emptywt>
    <location name="CG" unit="M"> <x> 0.0 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
  </mass_balance>

  <ground_reactions>
    <!-- Skid points only so JSBSim accepts the model; cosim never lands the aircraft. -->
    <contact type="STRUCTURE" name="nose">
      <location unit="M"> <x> -0.35 </x> <y> 0.0 </y> <z> -0.05 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 2000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 50 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="tail">
      <location unit="M"> <x> 0.2 </x> <y> 0.0 </y> <z> -0.05 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 2000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 50 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="left wingtip">
      <location unit="M"> <x> 0.3 </x> <y> -0.71 </y> <z> 0.0 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 2000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 50 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="right wingtip">
      <location unit="M"> <x> 0.3 </x> <y> 0.71 </y> <z> 0.0 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 2000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 50 </damping_coeff>
    </contact>
  </ground_reactions>

  <propulsion>
    <engine file="zagi_motor">
      <location unit="M"> <x> 0.25 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
      <orient unit="DEG"> <roll> 0.0 </roll> <pitch> 0.0 </pitch> <yaw> 0.0 </yaw> </orient>
      <thruster file="prop_8x6">
        <!-- Pusher on the centre line, thrust through the centre of gravity. -->
        <location unit="M"> <x> 0.26 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
        <orient unit="DEG"> <roll> 0.0 </roll> <pitch> 0.0 </pitch> <yaw> 0.0 </yaw> </orient>
        <sense> 1 </sense>
        <p_factor> 0.0 </p_factor>
      </thruster>
    </engine>
  </propulsion>

  <system file="cosim_autopilot"/>

  <flight_control name="zagi servos">
    <!-- ASSUMED servos (see README.md, "Actuators"): one standard hobby servo per elevon,
         first-order lag 40 ms (lag 25 rad/s, Tustin in JSBSim) and 0.15 s/60 deg
         (6.98 rad/s) slew. The autopilot's elevator and aileron commands are mixed into
         left = e + a and right = e - a, each servo lags and slews, and the aerodynamics see
         the de-mixed elevator (L + R)/2 and aileron (L - R)/2. Each elevon travels +-25 deg, so
         elevator and aileron share it: together they saturate before either alone.
         ESC and motor command lag 20 ms. There is no rudder: its command moves nothing. -->
    <channel name="surfaces">
      <fcs_function name="fcs/elevon-left-cmd-rad">
        <function><product><value> 0.4363 </value><sum><property>fcs/elevator-cmd-norm</property>
          <product><value> 1.0 </value><property>fcs/aileron-cmd-norm</property></product></sum></product></function>
      </fcs_function>
      <actuator name="fcs/elevon-left-pos-rad">
        <input>fcs/elevon-left-cmd-rad</input>
        <lag> 25.0 </lag>
        <rate_limit> 6.98 </rate_limit>
        <clipto> <min> -0.4363 </min> <max> 0.4363 </max> </clipto>
      </actuator>
      <fcs_function name="fcs/elevon-right-cmd-rad">
        <function><product><value> 0.4363 </value><sum><property>fcs/elevator-cmd-norm</property>
          <product><value> -1.0 </value><property>fcs/aileron-cmd-norm</property></product></sum></product></function>
      </fcs_function>
      <actuator name="fcs/elevon-right-pos-rad">
        <input>fcs/elevon-right-cmd-rad</input>
        <lag> 25.0 </lag>
        <rate_limit> 6.98 </rate_limit>
        <clipto> <min> -0.4363 </min> <max> 0.4363 </max> </clipto>
      </actuator>
      <fcs_function name="fcs/elevator-pos-rad">
        <function><product><value> 0.5 </value><sum><property>fcs/elevon-left-pos-rad</property>
          <property>fcs/elevon-right-pos-rad</property></sum></product></function>
        <clipto> <min> -0.4363 </min> <max> 0.4363 </max> </clipto>
      </fcs_function>
      <fcs_function name="fcs/aileron-pos-rad">
        <function><product><value> 0.5 </value><difference><property>fcs/elevon-left-pos-rad</property>
          <property>fcs/elevon-right-pos-rad</property></difference></product></function>
        <clipto> <min> -0.4363 </min> <max> 0.4363 </max> </clipto>
      </fcs_function>
      <pure_gain name="fcs/rudder-pos-rad">
        <input>fcs/rudder-cmd-norm</input>
        <gain> 0.4363 </gain>
        <clipto> <min> -0.4363 </min> <max> 0.4363 </max> </clipto>
      </pure_gain>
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
        <description>CL(alpha): CL0 0.09167, CLalpha 3.5016, blended to a flat plate (M 50, alpha0 0.4712)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <table>
            <independentVar lookup="row">aero/alpha-rad</independentVar>
            <tableData>
             -0.600  -0.52863
             -0.500  -0.64395
             -0.450  -1.18986
             -0.400  -1.28050
             -0.300  -0.95866
             -0.200  -0.60865
             -0.100  -0.25849
             -0.050  -0.08341
              0.000   0.09167
              0.025   0.17921
              0.050   0.26675
              0.075   0.35429
              0.100   0.44183
              0.125   0.52937
              0.150   0.61691
              0.200   0.79199
              0.250   0.96706
              0.300   1.14196
              0.350   1.31468
              0.400   1.45877
              0.430   1.45250
              0.450   1.32603
              0.470   1.07215
              0.490   0.78878
              0.510   0.59961
              0.550   0.49543
              0.600   0.52892
              0.800   0.71705
              1.000   0.76515
              1.200   0.62956
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/lift_q">
        <description>CLq 2.8932</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/ci2vel</property>
          <property>velocities/q-aero-rad_sec</property>
          <value>2.8932</value>
        </product>
      </function>
      <function name="aero/lift_de">
        <description>CLde 0.2724</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>fcs/elevator-pos-rad</property>
          <value>0.2724</value>
        </product>
      </function>
    </axis>

    <axis name="DRAG">
      <function name="aero/drag_alpha">
        <description>CD(alpha) = CDp 0.0254 + (CL0 + CLalpha alpha)^2 / (pi e AR), e 0.9</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <table>
            <independentVar lookup="row">aero/alpha-rad</independentVar>
            <tableData>
             -0.600   0.20812
             -0.500   0.14998
             -0.450   0.12508
             -0.400   0.10295
             -0.300   0.06701
             -0.200   0.04217
             -0.100   0.02842
             -0.050   0.02571
              0.000   0.02578
              0.025   0.02685
              0.050   0.02862
              0.075   0.03108
              0.100   0.03424
              0.125   0.03808
              0.150   0.04262
              0.200   0.05379
              0.250   0.06773
              0.300   0.08444
              0.350   0.10393
              0.400   0.12619
              0.430   0.14088
              0.450   0.15123
              0.470   0.16202
              0.490   0.17325
              0.510   0.18493
              0.550   0.20962
              0.600   0.24298
              0.800   0.40417
              1.000   0.60975
              1.200   0.85973
            </tableData>
          </table>
        </product>
      </function>
    </axis>

    <axis name="SIDE">
      <function name="aero/side_beta">
        <description>CYbeta -0.19 (ASSUMED: Beard -0.07359 plus the winglets, -Cnbeta/(l/b); see README)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/beta-rad</property>
          <value>-0.19</value>
        </product>
      </function>
    </axis>

    <axis name="ROLL">
      <function name="aero/roll_beta">
        <description>Clbeta -0.02854</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/beta-rad</property>
          <value>-0.02854</value>
        </product>
      </function>
      <function name="aero/roll_p">
        <description>Clp -0.3209</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/p-aero-rad_sec</property>
          <value>-0.3209</value>
        </product>
      </function>
      <function name="aero/roll_r">
        <description>Clr 0.03066</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/r-aero-rad_sec</property>
          <value>0.03066</value>
        </product>
      </function>
      <function name="aero/roll_da">
        <description>Clda 0.1682</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>fcs/aileron-pos-rad</property>
          <value>0.1682</value>
        </product>
      </function>
    </axis>

    <axis name="PITCH">
      <function name="aero/pitch_0">
        <description>Cm0 -0.02338</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <value>-0.02338</value>
        </product>
      </function>
      <function name="aero/pitch_alpha">
        <description>Cmalpha -0.5675</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>aero/alpha-rad</property>
          <value>-0.5675</value>
        </product>
      </function>
      <function name="aero/pitch_q">
        <description>Cmq -1.3990</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>aero/ci2vel</property>
          <property>velocities/q-aero-rad_sec</property>
          <value>-1.399</value>
        </product>
      </function>
      <function name="aero/pitch_de">
        <description>Cmde -0.3254</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>fcs/elevator-pos-rad</property>
          <value>-0.3254</value>
        </product>
      </function>
    </axis>

    <axis name="YAW">
      <function name="aero/yaw_beta">
        <description>Cnbeta 0.030 (ASSUMED: winglets; Beard gives -0.0004, see README)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/beta-rad</property>
          <value>0.030</value>
        </product>
      </function>
      <function name="aero/yaw_p">
        <description>Cnp -0.01297</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/p-aero-rad_sec</property>
          <value>-0.01297</value>
        </product>
      </function>
      <function name="aero/yaw_r">
        <description>Cnr -0.0195 (ASSUMED: Beard -0.00434 plus the winglets, -2 Cnbeta l/b with l/b 0.25; see README)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/r-aero-rad_sec</property>
          <value>-0.0195</value>
        </product>
      </function>
      <function name="aero/yaw_da">
        <description>Cnda -0.00328</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>fcs/aileron-pos-rad</property>
          <value>-0.00328</value>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
