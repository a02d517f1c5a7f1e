<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-20T20:28:04.433115+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="plain/i24_westbound.nod.xml"/>
        <edge-files value="plain/i24_westbound.edg.xml"/>
        <connection-files value="plain/i24_westbound.con.xml"/>
    </input>

    <output>
        <output-file value="i24_westbound_bottleneck.net.xml"/>
        <output.street-names value="true"/>
    </output>

    <processing>
        <offset.disable-normalization value="true"/>
    </processing>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

    <report>
        <xml-validation value="never"/>
    </report>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="-527500.00,-3980700.00" convBoundary="-2820.01,1000.33,10831.05,14937.05" origBoundary="524679.990000,3981700.330000,538331.050000,3995637.050000" projParameter="+proj=utm +zone=16 +ellps=WGS84 +datum=WGS84 +units=m +no_defs"/>

    <edge id=":dn01_0" function="internal">
        <lane id=":dn01_0_0" index="0" speed="31.29" length="8.21" width="3.66" shape="468.92,11008.13 467.77,11010.41 467.77,11012.38 467.77,11014.35 466.62,11016.62"/>
        <lane id=":dn01_0_1" index="1" speed="31.29" length="8.21" width="3.66" shape="468.92,11008.13 463.80,11014.28"/>
        <lane id=":dn01_0_2" index="2" speed="31.29" length="8.21" width="3.66" shape="466.11,11005.79 460.99,11011.94"/>
        <lane id=":dn01_0_3" index="3" speed="31.29" length="8.21" width="3.66" shape="463.30,11003.45 458.18,11009.60"/>
        <lane id=":dn01_0_4" index="4" speed="31.29" length="8.21" width="3.66" shape="460.49,11001.11 455.37,11007.25"/>
    </edge>
    <edge id=":dn02_0" function="internal">
        <lane id=":dn02_0_0" index="0" speed="25.70" length="11.55" width="3.66" shape="226.89,11310.89 219.15,11319.46"/>
    </edge>
    <edge id=":dn02_1" function="internal">
        <lane id=":dn02_1_0" index="0" speed="31.29" length="8.11" width="3.66" shape="221.53,11310.89 216.34,11317.12"/>
        <lane id=":dn02_1_1" index="1" speed="31.29" length="8.11" width="3.66" shape="218.72,11308.55 213.53,11314.78"/>
        <lane id=":dn02_1_2" index="2" speed="31.29" length="8.11" width="3.66" shape="215.90,11306.20 210.71,11312.44"/>
        <lane id=":dn02_1_3" index="3" speed="31.29" length="8.11" width="3.66" shape="213.09,11303.86 207.90,11310.09"/>
        <lane id=":dn02_1_4" index="4" speed="31.29" length="8.11" width="3.66" shape="210.28,11301.52 205.09,11307.75"/>
    </edge>
    <edge id=":dn03_0" function="internal">
        <lane id=":dn03_0_0" index="0" speed="31.29" length="8.00" width="3.66" shape="116.43,11437.09 111.31,11443.23"/>
        <lane id=":dn03_0_1" index="1" speed="31.29" length="8.00" width="3.66" shape="113.61,11434.74 108.49,11440.89"/>
        <lane id=":dn03_0_2" index="2" speed="31.29" length="8.00" width="3.66" shape="110.80,11432.40 105.68,11438.55"/>
        <lane id=":dn03_0_3" index="3" speed="31.29" length="8.00" width="3.66" shape="107.99,11430.06 102.87,11436.21"/>
        <lane id=":dn03_0_4" index="4" speed="31.29" length="8.00" width="3.66" shape="105.18,11427.72 100.06,11433.86"/>
    </edge>
    <edge id=":dn04_0" function="internal">
        <lane id=":dn04_0_0" index="0" speed="25.70" length="11.51" width="3.66" shape="-736.03,12460.61 -738.25,12463.34 -739.76,12465.35 -741.12,12467.30 -742.87,12469.86"/>
    </edge>
    <edge id=":dn04_1" function="internal">
        <lane id=":dn04_1_0" index="0" speed="31.29" length="8.18" width="3.66" shape="-738.84,12458.27 -744.08,12464.55"/>
        <lane id=":dn04_1_1" index="1" speed="31.29" length="8.18" width="3.66" shape="-741.66,12455.93 -746.89,12462.21"/>
        <lane id=":dn04_1_2" index="2" speed="31.29" length="8.18" width="3.66" shape="-744.47,12453.58 -749.70,12459.87"/>
        <lane id=":dn04_1_3" index="3" speed="31.29" length="8.18" width="3.66" shape="-747.28,12451.24 -752.51,12457.52"/>
    </edge>
    <edge id=":dn05_0" function="internal">
        <lane id=":dn05_0_0" index="0" speed="25.70" length="11.55" width="3.66" shape="-1056.67,12846.30 -1064.41,12854.88"/>
    </edge>
    <edge id=":dn05_1" function="internal">
        <lane id=":dn05_1_0" index="0" speed="31.29" length="8.13" width="3.66" shape="-1062.02,12846.29 -1067.22,12852.54"/>
        <lane id=":dn05_1_1" index="1" speed="31.29" length="8.13" width="3.66" shape="-1064.83,12843.95 -1070.03,12850.20"/>
        <lane id=":dn05_1_2" index="2" speed="31.29" length="8.13" width="3.66" shape="-1067.64,12841.61 -1072.84,12847.86"/>
        <lane id=":dn05_1_3" index="3" speed="31.29" length="8.13" width="3.66" shape="-1070.45,12839.27 -1075.66,12845.51"/>
    </edge>
    <edge id=":dn06_0" function="internal">
        <lane id=":dn06_0_0" index="0" speed="31.29" length="8.00" width="3.66" shape="-1324.54,13161.49 -1329.66,13167.64"/>
        <lane id=":dn06_0_1" index="1" speed="31.29" length="8.00" width="3.66" shape="-1327.35,13159.15 -1332.47,13165.30"/>
        <lane id=":dn06_0_2" index="2" speed="31.29" length="8.00" width="3.66" shape="-1330.16,13156.81 -1335.28,13162.96"/>
        <lane id=":dn06_0_3" index="3" speed="31.29" length="8.00" width="3.66" shape="-1332.97,13154.47 -1338.09,13160.61"/>
    </edge>
    <edge id=":n01_0" function="internal">
        <lane id=":n01_0_0" index="0" speed="31.29" length="8.21" width="3.66" shape="9473.34,2340.68 9471.72,2342.65 9471.30,2344.58 9470.87,2346.50 9469.25,2348.47"/>
        <lane id=":n01_0_1" index="1" speed="31.29" length="8.21" width="3.66" shape="9473.34,2340.68 9467.01,2345.58"/>
        <lane id=":n01_0_2" index="2" speed="31.29" length="8.21" width="3.66" shape="9471.09,2337.78 9464.77,2342.68"/>
        <lane id=":n01_0_3" index="3" speed="31.29" length="8.21" width="3.66" shape="9468.85,2334.89 9462.53,2339.79"/>
        <lane id=":n01_0_4" index="4" speed="31.29" length="8.21" width="3.66" shape="9466.61,2332.00 9460.29,2336.89"/>
    </edge>
    <edge id=":n02_0" function="internal">
        <lane id=":n02_0_0" index="0" speed="25.70" length="11.56" width="3.66" shape="9244.51,2521.38 9235.62,2528.76"/>
    </edge>
    <edge id=":n02_1" function="internal">
        <lane id=":n02_1_0" index="0" speed="31.29" length="8.11" width="3.66" shape="9242.28,2518.48 9235.85,2523.42"/>
        <lane id=":n02_1_1" index="1" speed="31.29" length="8.11" width="3.66" shape="9240.05,2515.57 9233.62,2520.51"/>
        <lane id=":n02_1_2" index="2" speed="31.29" length="8.11" width="3.66" shape="9237.82,2512.67 9231.39,2517.61"/>
        <lane id=":n02_1_3" index="3" speed="31.29" length="8.11" width="3.66" shape="9235.59,2509.77 9229.16,2514.71"/>
    </edge>
    <edge id=":n03_0" function="internal">
        <lane id=":n03_0_0" index="0" speed="25.70" length="11.56" width="3.66" shape="8438.56,3146.50 8429.18,3153.24"/>
    </edge>
    <edge id=":n03_1" function="internal">
        <lane id=":n03_1_0" index="0" speed="31.29" length="8.09" width="3.66" shape="8433.34,3145.40 8426.94,3150.35"/>
        <lane id=":n03_1_1" index="1" speed="31.29" length="8.09" width="3.66" shape="8431.11,3142.50 8424.70,3147.45"/>
        <lane id=":n03_1_2" index="2" speed="31.29" length="8.09" width="3.66" shape="8428.87,3139.61 8422.46,3144.56"/>
        <lane id=":n03_1_3" index="3" speed="31.29" length="8.09" width="3.66" shape="8426.63,3136.71 8420.23,3141.66"/>
    </edge>
    <edge id=":n04_0" function="internal">
        <lane id=":n04_0_0" index="0" speed="31.29" length="8.00" width="3.66" shape="8197.34,3332.67 8191.30,3337.91"/>
        <lane id=":n04_0_1" index="1" speed="31.29" length="8.00" width="3.66" shape="8194.95,3329.91 8188.90,3335.14"/>
        <lane id=":n04_0_2" index="2" speed="31.29" length="8.00" width="3.66" shape="8192.55,3327.14 8186.50,3332.38"/>
        <lane id=":n04_0_3" index="3" speed="31.29" length="8.00" width="3.66" shape="8190.15,3324.37 8184.11,3329.61"/>
    </edge>
    <edge id=":n05_0" function="internal">
        <lane id=":n05_0_0" index="0" speed="31.29" length="8.21" width="3.66" shape="7017.38,4582.77 7016.12,4585.00 7016.03,4586.96 7015.94,4588.93 7014.68,4591.15"/>
        <lane id=":n05_0_1" index="1" speed="31.29" length="8.21" width="3.66" shape="7017.38,4582.77 7011.98,4588.68"/>
        <lane id=":n05_0_2" index="2" speed="31.29" length="8.21" width="3.66" shape="7014.67,4580.31 7009.28,4586.21"/>
        <lane id=":n05_0_3" index="3" speed="31.29" length="8.21" width="3.66" shape="7011.97,4577.84 7006.58,4583.75"/>
        <lane id=":n05_0_4" index="4" speed="31.29" length="8.21" width="3.66" shape="7009.27,4575.37 7003.87,4581.28"/>
    </edge>
    <edge id=":n06_0" function="internal">
        <lane id=":n06_0_0" index="0" speed="25.70" length="11.55" width="3.66" shape="6924.50,4689.90 6917.07,4698.74"/>
    </edge>
    <edge id=":n06_1" function="internal">
        <lane id=":n06_1_0" index="0" speed="31.29" length="8.12" width="3.66" shape="6921.80,4687.43 6916.32,4693.42"/>
        <lane id=":n06_1_1" index="1" speed="31.29" length="8.12" width="3.66" shape="6919.09,4684.96 6913.62,4690.96"/>
        <lane id=":n06_1_2" index="2" speed="31.29" length="8.12" width="3.66" shape="6916.39,4682.49 6910.92,4688.49"/>
        <lane id=":n06_1_3" index="3" speed="31.29" length="8.12" width="3.66" shape="6913.69,4680.02 6908.21,4686.02"/>
    </edge>
    <edge id=":n07_0" function="internal">
        <lane id=":n07_0_0" index="0" speed="25.70" length="11.57" width="3.66" shape="6417.38,5246.00 6409.31,5254.29"/>
    </edge>
    <edge id=":n07_1" function="internal">
        <lane id=":n07_1_0" index="0" speed="31.29" length="8.09" width="3.66" shape="6412.06,5245.85 6406.61,5251.82"/>
        <lane id=":n07_1_1" index="1" speed="31.29" length="8.09" width="3.66" shape="6409.36,5243.38 6403.91,5249.35"/>
        <lane id=":n07_1_2" index="2" speed="31.29" length="8.09" width="3.66" shape="6406.66,5240.91 6401.20,5246.88"/>
        <lane id=":n07_1_3" index="3" speed="31.29" length="8.09" width="3.66" shape="6403.95,5238.44 6398.50,5244.41"/>
    </edge>
    <edge id=":n08_0" function="internal">
        <lane id=":n08_0_0" index="0" speed="31.29" length="8.00" width="3.66" shape="5651.33,6078.93 5645.94,6084.83"/>
        <lane id=":n08_0_1" index="1" speed="31.29" length="8.00" width="3.66" shape="5648.63,6076.46 5643.23,6082.37"/>
        <lane id=":n08_0_2" index="2" speed="31.29" length="8.00" width="3.66" shape="5645.93,6073.99 5640.53,6079.90"/>
        <lane id=":n08_0_3" index="3" speed="31.29" length="8.00" width="3.66" shape="5643.23,6071.52 5637.83,6077.43"/>
    </edge>
    <edge id=":n09_0" function="internal">
        <lane id=":n09_0_0" index="0" speed="31.29" length="8.21" width="3.66" shape="4646.07,7180.58 4644.82,7182.81 4644.73,7184.77 4644.64,7186.74 4643.39,7188.96"/>
        <lane id=":n09_0_1" index="1" speed="31.29" length="8.21" width="3.66" shape="4646.07,7180.58 4640.68,7186.49"/>
        <lane id=":n09_0_2" index="2" speed="31.29" length="8.21" width="3.66" shape="4643.37,7178.12 4637.98,7184.03"/>
        <lane id=":n09_0_3" index="3" speed="31.29" length="8.21" width="3.66" shape="4640.66,7175.65 4635.27,7181.56"/>
        <lane id=":n09_0_4" index="4" speed="31.29" length="8.21" width="3.66" shape="4637.96,7173.19 4632.57,7179.10"/>
    </edge>
    <edge id=":n10_0" function="internal">
        <lane id=":n10_0_0" index="0" speed="25.70" length="11.54" width="3.66" shape="4290.06,7568.34 4282.17,7576.76"/>
    </edge>
    <edge id=":n10_1" function="internal">
        <lane id=":n10_1_0" index="0" speed="31.29" length="8.11" width="3.66" shape="4287.49,7565.73 4281.70,7571.41"/>
        <lane id=":n10_1_1" index="1" speed="31.29" length="8.11" width="3.66" shape="4284.92,7563.12 4279.14,7568.80"/>
        <lane id=":n10_1_2" index="2" speed="31.29" length="8.11" width="3.66" shape="4282.36,7560.51 4276.57,7566.19"/>
        <lane id=":n10_1_3" index="3" speed="31.29" length="8.11" width="3.66" shape="4279.79,7557.90 4274.01,7563.58"/>
    </edge>
    <edge id=":n11_0" function="internal">
        <lane id=":n11_0_0" index="0" speed="25.70" length="11.52" width="3.66" shape="3872.87,7888.78 3863.17,7894.99"/>
    </edge>
    <edge id=":n11_1" function="internal">
        <lane id=":n11_1_0" index="0" speed="31.29" length="8.14" width="3.66" shape="3867.67,7887.28 3861.04,7892.00"/>
        <lane id=":n11_1_1" index="1" speed="31.29" length="8.14" width="3.66" shape="3865.55,7884.30 3858.92,7889.02"/>
        <lane id=":n11_1_2" index="2" speed="31.29" length="8.14" width="3.66" shape="3863.42,7881.32 3856.79,7886.04"/>
        <lane id=":n11_1_3" index="3" speed="31.29" length="8.14" width="3.66" shape="3861.30,7878.34 3854.67,7883.06"/>
    </edge>
    <edge id=":n12_0" function="internal">
        <lane id=":n12_0_0" index="0" speed="25.70" length="11.50" width="3.66" shape="3395.66,8227.59 3392.81,8229.65 3390.83,8231.20 3389.02,8232.73 3386.67,8234.76"/>
    </edge>
    <edge id=":n12_1" function="internal">
        <lane id=":n12_1_0" index="0" speed="31.29" length="8.17" width="3.66" shape="3393.55,8224.60 3386.87,8229.30"/>
        <lane id=":n12_1_1" index="1" speed="31.29" length="8.17" width="3.66" shape="3391.45,8221.61 3384.77,8226.31"/>
        <lane id=":n12_1_2" index="2" speed="31.29" length="8.17" width="3.66" shape="3389.34,8218.61 3382.66,8223.31"/>
        <lane id=":n12_1_3" index="3" speed="31.29" length="8.17" width="3.66" shape="3387.24,8215.62 3380.56,8220.32"/>
    </edge>
    <edge id=":n13_0" function="internal">
        <lane id=":n13_0_0" index="0" speed="25.70" length="11.43" width="3.66" shape="3091.51,8442.73 3088.76,8444.14 3086.67,8445.24 3084.54,8446.53 3081.67,8448.50"/>
    </edge>
    <edge id=":n13_1" function="internal">
        <lane id=":n13_1_0" index="0" speed="31.29" length="8.26" width="3.66" shape="3086.26,8440.73 3079.54,8445.52"/>
        <lane id=":n13_1_1" index="1" speed="31.29" length="8.26" width="3.66" shape="3084.14,8437.75 3077.42,8442.54"/>
        <lane id=":n13_1_2" index="2" speed="31.29" length="8.26" width="3.66" shape="3082.02,8434.77 3075.29,8439.56"/>
        <lane id=":n13_1_3" index="3" speed="31.29" length="8.26" width="3.66" shape="3079.89,8431.79 3073.17,8436.58"/>
    </edge>
    <edge id=":n14_0" function="internal">
        <lane id=":n14_0_0" index="0" speed="31.29" length="8.00" width="3.66" shape="2794.07,8648.23 2787.55,8652.87"/>
        <lane id=":n14_0_1" index="1" speed="31.29" length="8.00" width="3.66" shape="2791.95,8645.25 2785.43,8649.89"/>
        <lane id=":n14_0_2" index="2" speed="31.29" length="8.00" width="3.66" shape="2789.83,8642.27 2783.31,8646.90"/>
        <lane id=":n14_0_3" index="3" speed="31.29" length="8.00" width="3.66" shape="2787.71,8639.28 2781.19,8643.92"/>
    </edge>
    <edge id=":n15_0" function="internal">
        <lane id=":n15_0_0" index="0" speed="31.29" length="8.21" width="3.66" shape="885.53,10512.36 884.36,10514.63 884.35,10516.59 884.33,10518.56 883.16,10520.83"/>
        <lane id=":n15_0_1" index="1" speed="31.29" length="8.21" width="3.66" shape="885.53,10512.36 880.37,10518.47"/>
        <lane id=":n15_0_2" index="2" speed="31.29" length="8.21" width="3.66" shape="882.74,10510.00 877.57,10516.10"/>
        <lane id=":n15_0_3" index="3" speed="31.29" length="8.21" width="3.66" shape="879.95,10507.63 874.78,10513.74"/>
        <lane id=":n15_0_4" index="4" speed="31.29" length="8.21" width="3.66" shape="877.15,10505.27 871.98,10511.38"/>
    </edge>
    <edge id=":n16_0" function="internal">
        <lane id=":n16_0_0" index="0" speed="25.70" length="11.56" width="3.66" shape="736.60,10693.99 729.44,10703.06"/>
    </edge>
    <edge id=":n16_1" function="internal">
        <lane id=":n16_1_0" index="0" speed="31.29" length="8.17" width="3.66" shape="733.81,10691.62 728.53,10697.86"/>
        <lane id=":n16_1_1" index="1" speed="31.29" length="8.17" width="3.66" shape="731.01,10689.26 725.73,10695.49"/>
        <lane id=":n16_1_2" index="2" speed="31.29" length="8.17" width="3.66" shape="728.22,10686.89 722.94,10693.12"/>
        <lane id=":n16_1_3" index="3" speed="31.29" length="8.17" width="3.66" shape="725.43,10684.53 720.15,10690.76"/>
    </edge>
    <edge id=":n17_0" function="internal">
        <lane id=":n17_0_0" index="0" speed="31.29" length="0.30" width="3.66" shape="530.46,10934.25 530.27,10934.48"/>
        <lane id=":n17_0_1" index="1" speed="31.29" length="0.30" width="3.66" shape="527.65,10931.91 527.46,10932.14"/>
        <lane id=":n17_0_2" index="2" speed="31.29" length="0.30" width="3.66" shape="524.83,10929.57 524.64,10929.80"/>
        <lane id=":n17_0_3" index="3" speed="31.29" length="0.30" width="3.66" shape="522.02,10927.23 521.83,10927.46"/>
    </edge>

    <edge id="ds0" from="n17" to="dn01" name="I-24 WB from MM 57.10 (downstream corridor)" priority="13">
        <lane id="ds0_0" index="0" speed="31.29" length="95.85" width="3.66" shape="530.27,10934.48 468.92,11008.13"/>
        <lane id="ds0_1" index="1" speed="31.29" length="95.85" width="3.66" shape="527.46,10932.14 466.11,11005.79"/>
        <lane id="ds0_2" index="2" speed="31.29" length="95.85" width="3.66" shape="524.64,10929.80 463.30,11003.45"/>
        <lane id="ds0_3" index="3" speed="31.29" length="95.85" width="3.66" shape="521.83,10927.46 460.49,11001.11"/>
        <param key="i24sim.mm_from" value="57.100"/>
        <param key="i24sim.role" value="downstream"/>
    </edge>
    <edge id="ds1" from="dn01" to="dn02" name="I-24 WB from MM 57.04 (downstream corridor)" priority="13">
        <lane id="ds1_0" index="0" speed="31.29" length="382.96" width="3.66" shape="466.62,11016.62 221.53,11310.89"/>
        <lane id="ds1_1" index="1" speed="31.29" length="382.96" width="3.66" shape="463.80,11014.28 218.72,11308.55"/>
        <lane id="ds1_2" index="2" speed="31.29" length="382.96" width="3.66" shape="460.99,11011.94 215.90,11306.20"/>
        <lane id="ds1_3" index="3" speed="31.29" length="382.96" width="3.66" shape="458.18,11009.60 213.09,11303.86"/>
        <lane id="ds1_4" index="4" speed="31.29" length="382.96" width="3.66" shape="455.37,11007.25 210.28,11301.52"/>
        <param key="i24sim.mm_from" value="57.040"/>
        <param key="i24sim.role" value="downstream"/>
    </edge>
    <edge id="ds2" from="dn02" to="dn03" name="I-24 WB from MM 56.80 (downstream corridor)" priority="13">
        <lane id="ds2_0" index="0" speed="31.29" length="156.12" width="3.66" shape="219.15,11319.46 119.24,11439.43"/>
        <lane id="ds2_1" index="1" speed="31.29" length="156.12" width="3.66" shape="216.34,11317.12 116.43,11437.09"/>
        <lane id="ds2_2" index="2" speed="31.29" length="156.12" width="3.66" shape="213.53,11314.78 113.61,11434.74"/>
        <lane id="ds2_3" index="3" speed="31.29" length="156.12" width="3.66" shape="210.71,11312.44 110.80,11432.40"/>
        <lane id="ds2_4" index="4" speed="31.29" length="156.12" width="3.66" shape="207.90,11310.09 107.99,11430.06"/>
        <lane id="ds2_5" index="5" speed="31.29" length="156.12" width="3.66" shape="205.09,11307.75 105.18,11427.72"/>
        <param key="i24sim.mm_from" value="56.800"/>
        <param key="i24sim.role" value="downstream"/>
    </edge>
    <edge id="ds3" from="dn03" to="dn04" name="I-24 WB from MM 56.70 (downstream corridor)" priority="13">
        <lane id="ds3_0" index="0" speed="31.29" length="1324.02" width="3.66" shape="111.31,11443.23 -736.03,12460.61"/>
        <lane id="ds3_1" index="1" speed="31.29" length="1324.02" width="3.66" shape="108.49,11440.89 -738.84,12458.27"/>
        <lane id="ds3_2" index="2" speed="31.29" length="1324.02" width="3.66" shape="105.68,11438.55 -741.66,12455.93"/>
        <lane id="ds3_3" index="3" speed="31.29" length="1324.02" width="3.66" shape="102.87,11436.21 -744.47,12453.58"/>
        <lane id="ds3_4" index="4" speed="31.29" length="1324.02" width="3.66" shape="100.06,11433.86 -747.28,12451.24"/>
        <param key="i24sim.mm_from" value="56.700"/>
        <param key="i24sim.role" value="downstream"/>
    </edge>
    <edge id="ds4" from="dn04" to="dn05" name="I-24 WB from MM 55.90 (downstream corridor)" priority="13">
        <lane id="ds4_0" index="0" speed="31.29" length="496.80" width="3.66" shape="-744.08,12464.55 -1062.02,12846.29"/>
        <lane id="ds4_1" index="1" speed="31.29" length="496.80" width="3.66" shape="-746.89,12462.21 -1064.83,12843.95"/>
        <lane id="ds4_2" index="2" speed="31.29" length="496.80" width="3.66" shape="-749.70,12459.87 -1067.64,12841.61"/>
        <lane id="ds4_3" index="3" speed="31.29" length="496.80" width="3.66" shape="-752.51,12457.52 -1070.45,12839.27"/>
        <param key="i24sim.mm_from" value="55.900"/>
        <param key="i24sim.role" value="downstream"/>
    </edge>
    <edge id="ds5" from="dn05" to="dn06" name="I-24 WB from MM 55.60 (downstream corridor)" priority="13">
        <lane id="ds5_0" index="0" speed="31.29" length="402.08" width="3.66" shape="-1064.41,12854.88 -1321.72,13163.84"/>
        <lane id="ds5_1" index="1" speed="31.29" length="402.08" width="3.66" shape="-1067.22,12852.54 -1324.54,13161.49"/>
        <lane id="ds5_2" index="2" speed="31.29" length="402.08" width="3.66" shape="-1070.03,12850.20 -1327.35,13159.15"/>
        <lane id="ds5_3" index="3" speed="31.29" length="402.08" width="3.66" shape="-1072.84,12847.86 -1330.16,13156.81"/>
        <lane id="ds5_4" index="4" speed="31.29" length="402.08" width="3.66" shape="-1075.66,12845.51 -1332.97,13154.47"/>
        <param key="i24sim.mm_from" value="55.600"/>
        <param key="i24sim.role" value="downstream"/>
    </edge>
    <edge id="ds6" from="dn06" to="dn07" name="I-24 WB from MM 55.35 (downstream corridor)" priority="13">
        <lane id="ds6_0" index="0" speed="31.29" length="2313.39" width="3.66" shape="-1329.66,13167.64 -2810.17,14945.25"/>
        <lane id="ds6_1" index="1" speed="31.29" length="2313.39" width="3.66" shape="-1332.47,13165.30 -2812.98,14942.91"/>
        <lane id="ds6_2" index="2" speed="31.29" length="2313.39" width="3.66" shape="-1335.28,13162.96 -2815.79,14940.56"/>
        <lane id="ds6_3" index="3" speed="31.29" length="2313.39" width="3.66" shape="-1338.09,13160.61 -2818.60,14938.22"/>
        <param key="i24sim.mm_from" value="55.350"/>
        <param key="i24sim.role" value="downstream"/>
    </edge>
    <edge id="ml01" from="n00" to="n01" name="I-24 WB MM 66.07-64.87 (through)" priority="13" shape="10831.05,1000.33 10814.79,1020.85 10752.96,1099.45 10691.04,1178.04 10629.14,1256.51 10566.96,1334.88 10504.87,1413.24 10442.62,1491.26 10377.00,1566.44 10309.86,1640.18 10239.64,1710.87 10166.63,1778.80 10091.01,1843.84 10013.09,1906.18 9934.18,1967.59 9855.23,2028.92 9776.19,2090.14 9697.06,2151.36 9618.01,2212.47 9538.88,2273.70 9462.33,2333.00">
        <lane id="ml01_0" index="0" speed="31.29" length="1918.98" width="3.66" shape="10841.09,1008.29 10824.84,1028.79 10763.03,1107.37 10701.10,1185.97 10639.19,1264.46 10577.00,1342.84 10514.90,1421.21 10452.46,1499.47 10386.56,1574.96 10319.14,1649.01 10248.55,1720.08 10175.17,1788.35 10099.19,1853.70 10021.03,1916.24 9942.04,1977.70 9863.08,2039.04 9784.03,2100.27 9704.90,2161.49 9625.85,2222.60 9546.72,2283.83 9473.34,2340.68"/>
        <lane id="ml01_1" index="1" speed="31.29" length="1918.98" width="3.66" shape="10838.22,1006.01 10821.97,1026.52 10760.15,1105.11 10698.23,1183.70 10636.32,1262.19 10574.13,1340.56 10512.03,1418.93 10449.65,1497.12 10383.83,1572.53 10316.49,1646.49 10246.00,1717.45 10172.73,1785.62 10096.85,1850.88 10018.76,1913.36 9939.80,1974.81 9860.84,2036.15 9781.79,2097.38 9702.66,2158.60 9623.61,2219.71 9544.48,2280.94 9471.09,2337.78"/>
        <lane id="ml01_2" index="2" speed="31.29" length="1918.98" width="3.66" shape="10835.35,1003.74 10819.10,1024.25 10757.27,1102.85 10695.35,1181.44 10633.45,1259.92 10571.26,1338.29 10509.17,1416.66 10446.84,1494.78 10381.10,1570.09 10313.84,1643.96 10243.46,1714.82 10170.29,1782.89 10094.52,1848.07 10016.49,1910.49 9937.55,1971.92 9858.59,2033.26 9779.55,2094.48 9700.42,2155.70 9621.37,2216.81 9542.24,2278.04 9468.85,2334.89"/>
        <lane id="ml01_3" index="3" speed="31.29" length="1918.98" width="3.66" shape="10832.48,1001.47 10816.23,1021.98 10754.40,1100.58 10692.48,1179.17 10630.58,1257.65 10568.39,1336.02 10506.30,1414.38 10444.03,1492.43 10378.37,1567.66 10311.19,1641.44 10240.91,1712.19 10167.85,1780.16 10092.18,1845.25 10014.22,1907.62 9935.30,1969.03 9856.35,2030.37 9777.31,2091.59 9698.18,2152.81 9619.13,2213.92 9540.00,2275.15 9466.61,2332.00"/>
        <param key="i24sim.index" value="0"/>
        <param key="i24sim.mm_from" value="66.074"/>
        <param key="i24sim.mm_to" value="64.870"/>
        <param key="i24sim.role" value="mainline"/>
    </edge>
    <edge id="ml02" from="n01" to="n02" name="I-24 WB MM 64.87-64.69 (deceleration lane x64_decel)" priority="13" shape="9462.33,2333.00 9459.85,2334.92 9380.64,2395.92 9301.33,2456.92 9231.31,2510.75">
        <lane id="ml02_0" index="0" speed="31.29" length="283.53" width="3.66" shape="9469.25,2348.47 9390.69,2408.97 9311.37,2469.98 9244.51,2521.38"/>
        <lane id="ml02_1" index="1" speed="31.29" length="283.53" width="3.66" shape="9467.01,2345.58 9388.45,2406.07 9309.14,2467.07 9242.28,2518.48"/>
        <lane id="ml02_2" index="2" speed="31.29" length="283.53" width="3.66" shape="9464.77,2342.68 9386.22,2403.17 9306.91,2464.17 9240.05,2515.57"/>
        <lane id="ml02_3" index="3" speed="31.29" length="283.53" width="3.66" shape="9462.53,2339.79 9383.99,2400.27 9304.68,2461.27 9237.82,2512.67"/>
        <lane id="ml02_4" index="4" speed="31.29" length="283.53" width="3.66" shape="9460.29,2336.89 9381.76,2397.37 9302.45,2458.37 9235.59,2509.77"/>
        <param key="i24sim.index" value="1"/>
        <param key="i24sim.mm_from" value="64.870"/>
        <param key="i24sim.mm_to" value="64.685"/>
        <param key="i24sim.role" value="mainline"/>
        <param key="i24sim.section" value="x64_decel"/>
    </edge>
    <edge id="ml03" from="n02" to="n03" name="I-24 WB MM 64.69-64.04 (through)" priority="13" shape="9231.31,2510.75 9222.10,2517.83 9143.14,2579.29 9064.20,2640.63 8985.08,2701.85 8906.05,2763.09 8826.92,2824.32 8747.97,2885.67 8669.04,2947.01 8589.93,3008.24 8510.82,3069.36 8431.70,3130.48 8422.28,3137.76">
        <lane id="ml03_0" index="0" speed="31.29" length="1015.34" width="3.66" shape="9235.85,2523.42 9229.94,2527.96 9151.00,2589.40 9072.05,2650.75 8992.92,2711.98 8913.89,2773.22 8834.77,2834.44 8755.83,2895.78 8676.89,2957.13 8597.77,3018.37 8518.65,3079.50 8439.53,3140.62 8433.34,3145.40"/>
        <lane id="ml03_1" index="1" speed="31.29" length="1015.34" width="3.66" shape="9233.62,2520.51 9227.70,2525.07 9148.76,2586.51 9069.81,2647.86 8990.68,2709.08 8911.65,2770.32 8832.53,2831.55 8753.58,2892.89 8674.65,2954.24 8595.53,3015.48 8516.41,3076.60 8437.29,3137.72 8431.11,3142.50"/>
        <lane id="ml03_2" index="2" speed="31.29" length="1015.34" width="3.66" shape="9231.39,2517.61 9225.46,2522.17 9146.51,2583.62 9067.56,2644.97 8988.44,2706.19 8909.41,2767.43 8830.28,2828.66 8751.34,2890.00 8672.40,2951.35 8593.29,3012.58 8514.18,3073.70 8435.06,3134.82 8428.87,3139.61"/>
        <lane id="ml03_3" index="3" speed="31.29" length="1015.34" width="3.66" shape="9229.16,2514.71 9223.22,2519.28 9144.26,2580.73 9065.32,2642.08 8986.20,2703.30 8907.17,2764.54 8828.04,2825.77 8749.09,2887.11 8670.16,2948.46 8591.05,3009.69 8511.94,3070.81 8432.82,3131.93 8426.63,3136.71"/>
        <param key="i24sim.index" value="2"/>
        <param key="i24sim.mm_from" value="64.685"/>
        <param key="i24sim.mm_to" value="64.041"/>
        <param key="i24sim.role" value="mainline"/>
    </edge>
    <edge id="ml04" from="n03" to="n04" name="I-24 WB MM 64.04-63.85 (acceleration lane x64_accel)" priority="13" shape="8422.28,3137.76 8352.57,3191.62 8273.64,3253.25 8196.18,3316.73 8185.93,3325.61">
        <lane id="ml04_0" index="0" speed="31.29" length="293.42" width="3.66" shape="8429.18,3153.24 8362.67,3204.63 8283.93,3266.11 8206.79,3329.33 8199.74,3335.44"/>
        <lane id="ml04_1" index="1" speed="31.29" length="293.42" width="3.66" shape="8426.94,3150.35 8360.43,3201.74 8281.64,3263.25 8204.44,3326.53 8197.34,3332.67"/>
        <lane id="ml04_2" index="2" speed="31.29" length="293.42" width="3.66" shape="8424.70,3147.45 8358.18,3198.85 8279.36,3260.40 8202.08,3323.73 8194.95,3329.91"/>
        <lane id="ml04_3" index="3" speed="31.29" length="293.42" width="3.66" shape="8422.46,3144.56 8355.94,3195.96 8277.07,3257.54 8199.72,3320.93 8192.55,3327.14"/>
        <lane id="ml04_4" index="4" speed="31.29" length="293.42" width="3.66" shape="8420.23,3141.66 8353.69,3193.07 8274.78,3254.68 8197.36,3318.13 8190.15,3324.37"/>
        <param key="i24sim.index" value="3"/>
        <param key="i24sim.mm_from" value="64.041"/>
        <param key="i24sim.mm_to" value="63.850"/>
        <param key="i24sim.role" value="mainline"/>
        <param key="i24sim.section" value="x64_accel"/>
    </edge>
    <edge id="ml05" from="n04" to="n05" name="I-24 WB MM 63.85-62.83 (through)" priority="13" shape="8185.93,3325.61 8120.40,3382.44 8046.79,3450.28 7974.98,3520.23 7905.16,3592.08 7837.28,3665.64 7769.73,3739.37 7702.47,3813.43 7635.12,3887.35 7567.69,3961.17 7500.26,4035.00 7432.82,4108.82 7365.38,4182.76 7297.95,4256.58 7230.61,4330.41 7163.18,4404.35 7095.76,4478.17 7028.24,4551.88 7005.22,4577.09">
        <lane id="ml05_0" index="0" speed="31.29" length="1712.64" width="3.66" shape="8191.30,3337.91 8128.94,3391.99 8055.60,3459.58 7984.04,3529.28 7914.46,3600.89 7846.71,3674.31 7779.19,3748.00 7711.95,3822.05 7644.58,3895.98 7577.15,3969.81 7509.72,4043.64 7442.28,4117.46 7374.84,4191.40 7307.41,4265.22 7240.07,4339.04 7172.64,4412.99 7105.21,4486.82 7037.69,4560.53 7017.38,4582.77"/>
        <lane id="ml05_1" index="1" speed="31.29" length="1712.64" width="3.66" shape="8188.90,3335.14 8126.50,3389.26 8053.08,3456.92 7981.45,3526.70 7911.80,3598.37 7844.02,3671.83 7776.49,3745.54 7709.24,3819.59 7641.88,3893.52 7574.45,3967.34 7507.02,4041.17 7439.58,4114.99 7372.14,4188.93 7304.71,4262.75 7237.37,4336.58 7169.94,4410.52 7102.51,4484.35 7034.99,4558.06 7014.67,4580.31"/>
        <lane id="ml05_2" index="2" speed="31.29" length="1712.64" width="3.66" shape="8186.50,3332.38 8124.06,3386.53 8050.57,3454.27 7978.86,3524.11 7909.15,3595.86 7841.32,3669.36 7773.79,3743.07 7706.53,3817.12 7639.18,3891.05 7571.74,3964.87 7504.31,4038.70 7436.87,4112.52 7369.43,4186.46 7302.00,4260.28 7234.67,4334.11 7167.24,4408.05 7099.81,4481.88 7032.29,4555.59 7011.97,4577.84"/>
        <lane id="ml05_3" index="3" speed="31.29" length="1712.64" width="3.66" shape="8184.11,3329.61 8121.62,3383.80 8048.05,3451.61 7976.27,3521.52 7906.49,3593.34 7838.63,3666.88 7771.08,3740.60 7703.82,3814.66 7636.47,3888.58 7569.04,3962.40 7501.61,4036.23 7434.17,4110.05 7366.73,4183.99 7299.30,4257.81 7231.96,4331.64 7164.53,4405.58 7097.11,4479.41 7029.59,4553.12 7009.27,4575.37"/>
        <param key="i24sim.index" value="4"/>
        <param key="i24sim.mm_from" value="63.850"/>
        <param key="i24sim.mm_to" value="62.830"/>
        <param key="i24sim.role" value="mainline"/>
    </edge>
    <edge id="ml06" from="n05" to="n06" name="I-24 WB MM 62.83-62.74 (deceleration lane x62_decel)" priority="13" shape="7005.22,4577.09 6960.81,4625.72 6909.58,4681.81">
        <lane id="ml06_0" index="0" speed="31.29" length="133.73" width="3.66" shape="7014.68,4591.15 6972.97,4636.83 6924.50,4689.90"/>
        <lane id="ml06_1" index="1" speed="31.29" length="133.73" width="3.66" shape="7011.98,4588.68 6970.27,4634.36 6921.80,4687.43"/>
        <lane id="ml06_2" index="2" speed="31.29" length="133.73" width="3.66" shape="7009.28,4586.21 6967.57,4631.89 6919.09,4684.96"/>
        <lane id="ml06_3" index="3" speed="31.29" length="133.73" width="3.66" shape="7006.58,4583.75 6964.86,4629.42 6916.39,4682.49"/>
        <lane id="ml06_4" index="4" speed="31.29" length="133.73" width="3.66" shape="7003.87,4581.28 6962.16,4626.95 6913.69,4680.02"/>
        <param key="i24sim.index" value="5"/>
        <param key="i24sim.mm_from" value="62.830"/>
        <param key="i24sim.mm_to" value="62.742"/>
        <param key="i24sim.role" value="mainline"/>
        <param key="i24sim.section" value="x62_decel"/>
    </edge>
    <edge id="ml07" from="n06" to="n07" name="I-24 WB MM 62.74-62.29 (through)" priority="13" shape="6909.58,4681.81 6893.38,4699.55 6825.96,4773.49 6758.53,4847.31 6691.11,4921.14 6623.69,4994.98 6556.27,5068.92 6488.85,5142.75 6421.43,5216.58 6399.88,5240.19">
        <lane id="ml07_0" index="0" speed="31.29" length="747.96" width="3.66" shape="6916.32,4693.42 6902.84,4708.18 6835.42,4782.13 6767.99,4855.95 6700.57,4929.78 6633.15,5003.61 6565.73,5077.55 6498.31,5151.39 6430.89,5225.22 6412.06,5245.85"/>
        <lane id="ml07_1" index="1" speed="31.29" length="747.96" width="3.66" shape="6913.62,4690.96 6900.14,4705.72 6832.72,4779.66 6765.29,4853.48 6697.87,4927.31 6630.45,5001.15 6563.03,5075.09 6495.61,5148.92 6428.19,5222.75 6409.36,5243.38"/>
        <lane id="ml07_2" index="2" speed="31.29" length="747.96" width="3.66" shape="6910.92,4688.49 6897.44,4703.25 6830.02,4777.19 6762.58,4851.01 6695.16,4924.84 6627.75,4998.68 6560.33,5072.62 6492.90,5146.45 6425.48,5220.28 6406.66,5240.91"/>
        <lane id="ml07_3" index="3" speed="31.29" length="747.96" width="3.66" shape="6908.21,4686.02 6894.73,4700.78 6827.31,4774.72 6759.88,4848.54 6692.46,4922.37 6625.04,4996.21 6557.62,5070.15 6490.20,5143.98 6422.78,5217.81 6403.95,5238.44"/>
        <param key="i24sim.index" value="6"/>
        <param key="i24sim.mm_from" value="62.742"/>
        <param key="i24sim.mm_to" value="62.285"/>
        <param key="i24sim.role" value="mainline"/>
    </edge>
    <edge id="ml08" from="n07" to="n08" name="I-24 WB MM 62.29-61.54 (added lane x62_added)" priority="13" shape="6399.88,5240.19 6354.01,5290.41 6286.60,5364.36 6219.19,5438.19 6151.77,5512.02 6084.27,5585.86 6016.86,5659.69 5949.45,5733.53 5882.04,5807.36 5814.54,5881.20 5747.14,5955.04 5679.73,6028.87 5639.18,6073.24">
        <lane id="ml08_0" index="0" speed="31.29" length="1120.07" width="3.66" shape="6409.31,5254.29 6366.18,5301.51 6298.77,5375.46 6231.35,5449.30 6163.93,5523.13 6096.43,5596.97 6029.02,5670.79 5961.61,5744.63 5894.20,5818.47 5826.70,5892.31 5759.30,5966.14 5691.89,6039.98 5654.04,6081.40"/>
        <lane id="ml08_1" index="1" speed="31.29" length="1120.07" width="3.66" shape="6406.61,5251.82 6363.47,5299.04 6296.06,5372.99 6228.65,5446.83 6161.23,5520.66 6093.73,5594.50 6026.32,5668.33 5958.91,5742.17 5891.50,5816.00 5824.00,5889.84 5756.60,5963.68 5689.19,6037.51 5651.33,6078.93"/>
        <lane id="ml08_2" index="2" speed="31.29" length="1120.07" width="3.66" shape="6403.91,5249.35 6360.77,5296.58 6293.36,5370.53 6225.95,5444.36 6158.53,5518.19 6091.03,5592.03 6023.62,5665.86 5956.21,5739.70 5888.80,5813.53 5821.30,5887.37 5753.90,5961.21 5686.49,6035.04 5648.63,6076.46"/>
        <lane id="ml08_3" index="3" speed="31.29" length="1120.07" width="3.66" shape="6401.20,5246.88 6358.07,5294.11 6290.66,5368.06 6223.24,5441.89 6155.82,5515.72 6088.32,5589.56 6020.91,5663.39 5953.50,5737.23 5886.09,5811.06 5818.59,5884.90 5751.19,5958.74 5683.78,6032.57 5645.93,6073.99"/>
        <lane id="ml08_4" index="4" speed="31.29" length="1120.07" width="3.66" shape="6398.50,5244.41 6355.36,5291.64 6287.95,5365.59 6220.54,5439.42 6153.12,5513.25 6085.62,5587.09 6018.21,5660.92 5950.80,5734.76 5883.39,5808.59 5815.89,5882.43 5748.49,5956.27 5681.08,6030.10 5643.23,6071.52"/>
        <param key="i24sim.index" value="7"/>
        <param key="i24sim.mm_from" value="62.285"/>
        <param key="i24sim.mm_to" value="61.536"/>
        <param key="i24sim.role" value="mainline"/>
        <param key="i24sim.section" value="x62_added"/>
    </edge>
    <edge id="ml09" from="n08" to="n09" name="I-24 WB MM 61.54-60.52 (through)" priority="13" shape="5639.18,6073.24 5612.24,6102.71 5544.83,6176.55 5477.43,6250.39 5410.03,6324.35 5342.63,6398.18 5275.23,6472.03 5207.83,6545.98 5140.44,6619.82 5073.04,6693.66 5005.64,6767.62 4938.25,6841.46 4870.86,6915.30 4803.38,6989.15 4735.99,7062.99 4668.60,7136.84 4633.91,7174.91">
        <lane id="ml09_0" index="0" speed="31.29" length="1483.38" width="3.66" shape="5645.94,6084.83 5621.70,6111.35 5554.29,6185.19 5486.89,6259.02 5419.49,6332.98 5352.09,6406.82 5284.69,6480.66 5217.29,6554.61 5149.90,6628.46 5082.50,6702.29 5015.11,6776.25 4947.71,6850.10 4880.32,6923.94 4812.84,6997.79 4745.45,7071.63 4678.06,7145.47 4646.07,7180.58"/>
        <lane id="ml09_1" index="1" speed="31.29" length="1483.38" width="3.66" shape="5643.23,6082.37 5619.00,6108.88 5551.59,6182.72 5484.19,6256.56 5416.79,6330.52 5349.39,6404.35 5281.99,6478.20 5214.59,6552.15 5147.20,6625.99 5079.80,6699.83 5012.40,6773.79 4945.01,6847.63 4877.62,6921.47 4810.14,6995.32 4742.75,7069.16 4675.36,7143.01 4643.37,7178.12"/>
        <lane id="ml09_2" index="2" speed="31.29" length="1483.38" width="3.66" shape="5640.53,6079.90 5616.29,6106.41 5548.88,6180.25 5481.49,6254.09 5414.09,6328.05 5346.68,6401.88 5279.29,6475.73 5211.89,6549.68 5144.49,6623.52 5077.10,6697.36 5009.70,6771.32 4942.31,6845.16 4874.91,6919.00 4807.43,6992.85 4740.05,7066.69 4672.66,7140.54 4640.66,7175.65"/>
        <lane id="ml09_3" index="3" speed="31.29" length="1483.38" width="3.66" shape="5637.83,6077.43 5613.59,6103.94 5546.18,6177.78 5478.78,6251.62 5411.38,6325.58 5343.98,6399.41 5276.58,6473.26 5209.18,6547.21 5141.79,6621.05 5074.39,6694.89 5006.99,6768.85 4939.60,6842.69 4872.21,6916.53 4804.73,6990.38 4737.34,7064.22 4669.95,7138.07 4637.96,7173.19"/>
        <param key="i24sim.index" value="8"/>
        <param key="i24sim.mm_from" value="61.536"/>
        <param key="i24sim.mm_to" value="60.521"/>
        <param key="i24sim.role" value="mainline"/>
    </edge>
    <edge id="ml10" from="n09" to="n10" name="I-24 WB MM 60.52-60.21 (deceleration lane x60_decel)" priority="13" shape="4633.91,7174.91 4601.21,7210.79 4533.75,7284.63 4466.19,7358.24 4398.36,7431.75 4330.74,7505.25 4275.60,7559.45">
        <lane id="ml10_0" index="0" speed="31.29" length="518.11" width="3.66" shape="4643.39,7188.96 4613.38,7221.89 4545.90,7295.75 4478.31,7369.39 4410.47,7442.91 4342.58,7516.71 4290.06,7568.34"/>
        <lane id="ml10_1" index="1" speed="31.29" length="518.11" width="3.66" shape="4640.68,7186.49 4610.67,7219.42 4543.20,7293.28 4475.62,7366.91 4407.78,7440.43 4339.95,7514.16 4287.49,7565.73"/>
        <lane id="ml10_2" index="2" speed="31.29" length="518.11" width="3.66" shape="4637.98,7184.03 4607.97,7216.96 4540.50,7290.81 4472.92,7364.44 4405.09,7437.95 4337.32,7511.61 4284.92,7563.12"/>
        <lane id="ml10_3" index="3" speed="31.29" length="518.11" width="3.66" shape="4635.27,7181.56 4605.27,7214.49 4537.80,7288.34 4470.23,7361.96 4402.40,7435.47 4334.69,7509.07 4282.36,7560.51"/>
        <lane id="ml10_4" index="4" speed="31.29" length="518.11" width="3.66" shape="4632.57,7179.10 4602.56,7212.02 4535.10,7285.87 4467.54,7359.48 4399.71,7432.99 4332.06,7506.52 4279.79,7557.90"/>
        <param key="i24sim.index" value="9"/>
        <param key="i24sim.mm_from" value="60.521"/>
        <param key="i24sim.mm_to" value="60.208"/>
        <param key="i24sim.role" value="mainline"/>
        <param key="i24sim.section" value="x60_decel"/>
    </edge>
    <edge id="ml11" from="n10" to="n11" name="I-24 WB MM 60.21-59.89 (through)" priority="13" shape="4275.60,7559.45 4260.86,7573.93 4186.09,7639.70 4107.24,7700.42 4026.24,7758.84 3944.81,7816.87 3863.25,7874.70 3856.98,7879.17">
        <lane id="ml11_0" index="0" speed="31.29" length="520.42" width="3.66" shape="4281.70,7571.41 4269.59,7583.32 4194.24,7649.59 4114.90,7710.69 4033.70,7769.25 3952.23,7827.31 3870.66,7885.15 3867.67,7887.28"/>
        <lane id="ml11_1" index="1" speed="31.29" length="520.42" width="3.66" shape="4279.14,7568.80 4267.09,7580.63 4191.91,7646.77 4112.71,7707.76 4031.57,7766.28 3950.11,7824.33 3868.54,7882.16 3865.55,7884.30"/>
        <lane id="ml11_2" index="2" speed="31.29" length="520.42" width="3.66" shape="4276.57,7566.19 4264.60,7577.95 4189.58,7643.94 4110.52,7704.82 4029.44,7763.30 3947.99,7821.34 3866.43,7879.18 3863.42,7881.32"/>
        <lane id="ml11_3" index="3" speed="31.29" length="520.42" width="3.66" shape="4274.01,7563.58 4262.11,7575.27 4187.25,7641.11 4108.33,7701.89 4027.31,7760.33 3945.87,7818.36 3864.31,7876.19 3861.30,7878.34"/>
        <param key="i24sim.index" value="10"/>
        <param key="i24sim.mm_from" value="60.208"/>
        <param key="i24sim.mm_to" value="59.890"/>
        <param key="i24sim.role" value="mainline"/>
    </edge>
    <edge id="ml12" from="n11" to="n12" name="I-24 WB MM 59.89-59.54 (auxiliary lane x60_x59_aux)" priority="13" shape="3856.98,7879.17 3781.79,7932.76 3700.32,7990.81 3618.95,8048.86 3537.50,8106.92 3456.06,8164.96 3382.82,8216.49">
        <lane id="ml12_0" index="0" speed="31.29" length="573.71" width="3.66" shape="3863.17,7894.99 3791.35,7946.17 3709.88,8004.22 3628.51,8062.27 3547.06,8120.33 3465.58,8178.40 3395.66,8227.59"/>
        <lane id="ml12_1" index="1" speed="31.29" length="573.71" width="3.66" shape="3861.04,7892.00 3789.22,7943.19 3707.76,8001.24 3626.39,8059.29 3544.94,8117.35 3463.46,8175.41 3393.55,8224.60"/>
        <lane id="ml12_2" index="2" speed="31.29" length="573.71" width="3.66" shape="3858.92,7889.02 3787.10,7940.21 3705.63,7998.26 3624.26,8056.31 3542.81,8114.37 3461.35,8172.43 3391.45,8221.61"/>
        <lane id="ml12_3" index="3" speed="31.29" length="573.71" width="3.66" shape="3856.79,7886.04 3784.98,7937.23 3703.51,7995.28 3622.14,8053.33 3540.69,8111.39 3459.23,8169.44 3389.34,8218.61"/>
        <lane id="ml12_4" index="4" speed="31.29" length="573.71" width="3.66" shape="3854.67,7883.06 3782.85,7934.25 3701.38,7992.30 3620.01,8050.35 3538.56,8108.41 3457.12,8166.45 3387.24,8215.62"/>
        <param key="i24sim.index" value="11"/>
        <param key="i24sim.mm_from" value="59.890"/>
        <param key="i24sim.mm_to" value="59.535"/>
        <param key="i24sim.role" value="mainline"/>
        <param key="i24sim.section" value="x60_x59_aux"/>
    </edge>
    <edge id="ml13" from="n12" to="n13" name="I-24 WB MM 59.54-59.29 (through)" priority="13" shape="3382.82,8216.49 3374.36,8222.44 3292.39,8279.70 3210.19,8336.78 3128.70,8394.75 3075.57,8432.62">
        <lane id="ml13_0" index="0" speed="31.29" length="367.55" width="3.66" shape="3386.87,8229.30 3381.71,8232.93 3299.71,8290.21 3217.56,8347.26 3136.13,8405.19 3086.26,8440.73"/>
        <lane id="ml13_1" index="1" speed="31.29" length="367.55" width="3.66" shape="3384.77,8226.31 3379.61,8229.93 3297.62,8287.21 3215.45,8344.27 3134.01,8402.20 3084.14,8437.75"/>
        <lane id="ml13_2" index="2" speed="31.29" length="367.55" width="3.66" shape="3382.66,8223.31 3377.51,8226.94 3295.53,8284.21 3213.35,8341.27 3131.88,8399.22 3082.02,8434.77"/>
        <lane id="ml13_3" index="3" speed="31.29" length="367.55" width="3.66" shape="3380.56,8220.32 3375.41,8223.94 3293.44,8281.20 3211.24,8338.28 3129.76,8396.24 3079.89,8431.79"/>
        <param key="i24sim.index" value="12"/>
        <param key="i24sim.mm_from" value="59.535"/>
        <param key="i24sim.mm_to" value="59.290"/>
        <param key="i24sim.role" value="mainline"/>
    </edge>
    <edge id="ml14" from="n13" to="n14" name="I-24 WB MM 59.29-59.08 (acceleration lane x59_accel)" priority="13" shape="3075.57,8432.62 3047.26,8452.81 2965.72,8510.64 2884.18,8568.59 2802.64,8626.43 2783.39,8640.11">
        <lane id="ml14_0" index="0" speed="31.29" length="350.12" width="3.66" shape="3081.67,8448.50 3056.81,8466.23 2975.25,8524.07 2893.72,8582.02 2812.17,8639.86 2796.19,8651.22"/>
        <lane id="ml14_1" index="1" speed="31.29" length="350.12" width="3.66" shape="3079.54,8445.52 3054.68,8463.25 2973.14,8521.09 2891.60,8579.03 2810.05,8636.88 2794.07,8648.23"/>
        <lane id="ml14_2" index="2" speed="31.29" length="350.12" width="3.66" shape="3077.42,8442.54 3052.56,8460.27 2971.02,8518.10 2889.48,8576.05 2807.94,8633.89 2791.95,8645.25"/>
        <lane id="ml14_3" index="3" speed="31.29" length="350.12" width="3.66" shape="3075.29,8439.56 3050.44,8457.28 2968.90,8515.12 2887.36,8573.07 2805.82,8630.91 2789.83,8642.27"/>
        <lane id="ml14_4" index="4" speed="31.29" length="350.12" width="3.66" shape="3073.17,8436.58 3048.32,8454.30 2966.78,8512.13 2885.24,8570.08 2803.70,8627.92 2787.71,8639.28"/>
        <param key="i24sim.index" value="13"/>
        <param key="i24sim.mm_from" value="59.290"/>
        <param key="i24sim.mm_to" value="59.077"/>
        <param key="i24sim.role" value="mainline"/>
        <param key="i24sim.section" value="x59_accel"/>
    </edge>
    <edge id="ml15" from="n14" to="n15" name="I-24 WB MM 59.08-57.45 (through)" priority="13" shape="2783.39,8640.11 2721.11,8684.38 2639.57,8742.22 2558.04,8800.06 2476.50,8858.01 2394.88,8915.85 2313.35,8973.70 2231.81,9031.55 2150.38,9089.78 2070.16,9150.01 1993.07,9214.24 1920.02,9283.17 1851.07,9356.09 1785.56,9431.89 1720.98,9508.23 1656.33,9584.55 1591.60,9660.75 1526.86,9736.96 1462.21,9813.28 1397.47,9889.49 1332.83,9965.81 1268.10,10042.01 1203.37,10118.22 1138.64,10194.43 1073.81,10270.64 1009.17,10346.86 944.45,10423.18 879.72,10499.40 873.17,10507.14">
        <lane id="ml15_0" index="0" speed="31.29" length="2678.45" width="3.66" shape="2787.55,8652.87 2728.53,8694.83 2646.98,8752.67 2565.46,8810.50 2483.91,8868.46 2402.29,8926.30 2320.76,8984.15 2239.24,9041.98 2157.95,9100.11 2078.11,9160.06 2001.57,9223.83 1929.08,9292.24 1860.57,9364.68 1795.30,9440.22 1730.76,9516.51 1666.10,9592.84 1601.36,9669.04 1536.63,9745.25 1471.98,9821.57 1407.24,9897.78 1342.60,9974.10 1277.86,10050.30 1213.13,10126.51 1148.40,10202.73 1083.57,10278.93 1018.94,10355.15 954.22,10431.47 889.49,10507.69 885.53,10512.36"/>
        <lane id="ml15_1" index="1" speed="31.29" length="2678.45" width="3.66" shape="2785.43,8649.89 2726.41,8691.84 2644.86,8749.68 2563.34,8807.52 2481.80,8865.47 2400.17,8923.31 2318.64,8981.16 2237.12,9039.00 2155.79,9097.16 2075.84,9157.19 1999.14,9221.09 1926.49,9289.65 1857.86,9362.23 1792.51,9437.84 1727.96,9514.14 1663.31,9590.47 1598.57,9666.67 1533.84,9742.88 1469.19,9819.20 1404.45,9895.41 1339.81,9971.73 1275.07,10047.93 1210.34,10124.14 1145.61,10200.36 1080.78,10276.56 1016.15,10352.78 951.43,10429.10 886.70,10505.32 882.74,10510.00"/>
        <lane id="ml15_2" index="2" speed="31.29" length="2678.45" width="3.66" shape="2783.31,8646.90 2724.29,8688.86 2642.75,8746.70 2561.22,8804.54 2479.68,8862.49 2398.06,8920.33 2316.53,8978.18 2235.00,9036.02 2153.63,9094.21 2073.57,9154.32 1996.71,9218.35 1923.90,9287.06 1855.14,9359.77 1789.73,9435.46 1725.17,9511.78 1660.52,9588.10 1595.78,9664.30 1531.05,9740.51 1466.40,9816.83 1401.66,9893.04 1337.02,9969.36 1272.28,10045.56 1207.55,10121.77 1142.82,10197.99 1077.99,10274.19 1013.36,10350.41 948.64,10426.73 883.91,10502.95 879.95,10507.63"/>
        <lane id="ml15_3" index="3" speed="31.29" length="2678.45" width="3.66" shape="2781.19,8643.92 2722.17,8685.87 2640.63,8743.71 2559.10,8801.55 2477.56,8859.50 2395.94,8917.34 2314.41,8975.19 2232.87,9033.04 2151.46,9091.26 2071.30,9151.45 1994.28,9215.61 1921.31,9284.47 1852.43,9357.32 1786.95,9433.08 1722.38,9509.41 1657.73,9585.73 1592.99,9661.93 1528.26,9738.14 1463.61,9814.46 1398.87,9890.67 1334.23,9966.99 1269.49,10043.19 1204.76,10119.40 1140.03,10195.62 1075.20,10271.82 1010.57,10348.04 945.85,10424.36 881.12,10500.58 877.15,10505.27"/>
        <param key="i24sim.index" value="14"/>
        <param key="i24sim.mm_from" value="59.077"/>
        <param key="i24sim.mm_to" value="57.450"/>
        <param key="i24sim.role" value="mainline"/>
    </edge>
    <edge id="ml16" from="n15" to="n16" name="I-24 WB MM 57.45-57.30 (deceleration lane x57_decel)" priority="13" shape="873.17,10507.14 815.17,10575.73 750.53,10652.05 721.34,10686.52">
        <lane id="ml16_0" index="0" speed="31.29" length="226.85" width="3.66" shape="883.16,10520.83 827.74,10586.37 763.10,10662.69 736.60,10693.99"/>
        <lane id="ml16_1" index="1" speed="31.29" length="226.85" width="3.66" shape="880.37,10518.47 824.95,10584.01 760.31,10660.33 733.81,10691.62"/>
        <lane id="ml16_2" index="2" speed="31.29" length="226.85" width="3.66" shape="877.57,10516.10 822.15,10581.64 757.51,10657.96 731.01,10689.26"/>
        <lane id="ml16_3" index="3" speed="31.29" length="226.85" width="3.66" shape="874.78,10513.74 819.36,10579.28 754.72,10655.60 728.22,10686.89"/>
        <lane id="ml16_4" index="4" speed="31.29" length="226.85" width="3.66" shape="871.98,10511.38 816.57,10576.91 751.93,10653.23 725.43,10684.53"/>
        <param key="i24sim.index" value="15"/>
        <param key="i24sim.mm_from" value="57.450"/>
        <param key="i24sim.mm_to" value="57.300"/>
        <param key="i24sim.role" value="mainline"/>
        <param key="i24sim.section" value="x57_decel"/>
    </edge>
    <edge id="ml17" from="n16" to="n17" name="I-24 WB MM 57.30-57.10 (through)" priority="13" shape="721.34,10686.52 685.89,10728.38 621.51,10804.95 557.50,10881.74 520.52,10926.17">
        <lane id="ml17_0" index="0" speed="31.29" length="308.45" width="3.66" shape="728.53,10697.86 695.68,10736.64 631.33,10813.17 567.34,10889.94 530.46,10934.25"/>
        <lane id="ml17_1" index="1" speed="31.29" length="308.45" width="3.66" shape="725.73,10695.49 692.88,10734.28 628.53,10810.82 564.53,10887.60 527.65,10931.91"/>
        <lane id="ml17_2" index="2" speed="31.29" length="308.45" width="3.66" shape="722.94,10693.12 690.09,10731.92 625.72,10808.47 561.72,10885.25 524.83,10929.57"/>
        <lane id="ml17_3" index="3" speed="31.29" length="308.45" width="3.66" shape="720.15,10690.76 687.29,10729.56 622.91,10806.12 558.91,10882.91 522.02,10927.23"/>
        <param key="i24sim.index" value="16"/>
        <param key="i24sim.mm_from" value="57.300"/>
        <param key="i24sim.mm_to" value="57.100"/>
        <param key="i24sim.role" value="mainline"/>
    </edge>
    <edge id="x56_off" from="dn04" to="x56_off_end" name="Exit 56 Harding Pl (off-ramp)" priority="12" shape="-751.36,12453.28 -740.11,12462.65 -756.88,12486.93 -771.96,12512.61 -785.95,12539.21 -799.04,12566.55 -811.37,12594.53 -823.01,12623.08 -834.03,12652.15 -844.46,12681.70">
        <lane id="x56_off_0" index="0" speed="20.12" length="235.51" width="3.66" shape="-742.87,12469.86 -755.34,12487.91 -770.36,12513.50 -784.31,12540.03 -797.38,12567.31 -809.69,12595.24 -821.31,12623.75 -832.31,12652.78 -842.73,12682.31"/>
        <param key="i24sim.exit" value="56"/>
        <param key="i24sim.kind" value="off"/>
        <param key="i24sim.mm" value="55.900"/>
        <param key="i24sim.road" value="Harding Pl"/>
        <param key="i24sim.role" value="ramp"/>
    </edge>
    <edge id="x56_on" from="x56_on_start" to="dn05" name="Exit 56 Harding Pl (on-ramp)" priority="12" shape="-793.72,12620.77 -830.00,12647.32 -865.71,12674.35 -900.80,12701.90 -935.19,12730.03 -968.83,12758.79 -1001.57,12788.30 -1033.21,12818.71 -1063.17,12850.54 -1074.42,12841.17">
        <lane id="x56_on_0" index="0" speed="20.12" length="346.84" width="3.66" shape="-792.64,12622.25 -828.91,12648.79 -864.59,12675.80 -899.66,12703.33 -934.02,12731.43 -967.62,12760.17 -1000.32,12789.64 -1031.91,12820.00 -1056.67,12846.30"/>
        <param key="i24sim.exit" value="56"/>
        <param key="i24sim.kind" value="on"/>
        <param key="i24sim.mm" value="55.600"/>
        <param key="i24sim.road" value="Harding Pl"/>
        <param key="i24sim.role" value="ramp"/>
    </edge>
    <edge id="x57_off" from="n16" to="x57_off_end" name="Exit 57 Haywood Ln (off-ramp)" priority="12" shape="721.34,10686.52 732.51,10695.99 702.22,10735.86 673.77,10777.20 646.39,10819.52 620.13,10862.59 594.59,10906.40 569.79,10950.77 545.60,10995.69 521.98,11041.09">
        <lane id="x57_off_0" index="0" speed="20.12" length="397.04" width="3.66" shape="729.44,10703.06 703.70,10736.93 675.29,10778.22 647.94,10820.49 621.70,10863.53 596.18,10907.31 571.39,10951.65 547.22,10996.55 523.60,11041.93"/>
        <param key="i24sim.exit" value="57"/>
        <param key="i24sim.kind" value="off"/>
        <param key="i24sim.mm" value="57.300"/>
        <param key="i24sim.road" value="Haywood Ln"/>
        <param key="i24sim.role" value="ramp"/>
    </edge>
    <edge id="x57_on" from="x57_on_start" to="dn02" name="Exit 57 Haywood Ln (on-ramp)" priority="12" shape="489.49,11085.77 453.24,11112.28 417.57,11139.26 382.53,11166.77 348.17,11194.84 314.58,11223.56 281.88,11253.01 250.27,11283.39 220.35,11315.16 206.29,11303.45">
        <lane id="x57_on_0" index="0" speed="20.12" length="346.31" width="3.66" shape="490.57,11087.25 454.33,11113.75 418.69,11140.71 383.67,11168.20 349.34,11196.24 315.79,11224.94 283.13,11254.35 251.57,11284.68 226.89,11310.89"/>
        <param key="i24sim.exit" value="57"/>
        <param key="i24sim.kind" value="on"/>
        <param key="i24sim.mm" value="56.800"/>
        <param key="i24sim.road" value="Haywood Ln"/>
        <param key="i24sim.role" value="ramp"/>
    </edge>
    <edge id="x59_off" from="n12" to="x59_off_end" name="Exit 59 SR 254 Bell Rd (off-ramp)" priority="12" shape="3382.82,8216.49 3391.24,8228.46 3369.83,8246.70 3349.70,8266.68 3330.38,8287.83 3311.67,8309.96 3293.48,8332.86 3275.84,8356.47 3258.65,8380.74 3242.68,8405.27">
        <lane id="x59_off_0" index="0" speed="20.12" length="223.75" width="3.66" shape="3386.67,8234.76 3371.07,8248.05 3351.02,8267.95 3331.75,8289.04 3313.09,8311.12 3294.93,8333.98 3277.32,8357.55 3260.16,8381.77 3244.21,8406.27"/>
        <param key="i24sim.exit" value="59"/>
        <param key="i24sim.kind" value="off"/>
        <param key="i24sim.mm" value="59.535"/>
        <param key="i24sim.road" value="SR 254 Bell Rd"/>
        <param key="i24sim.role" value="ramp"/>
    </edge>
    <edge id="x59_on" from="x59_on_start" to="n13" name="Exit 59 SR 254 Bell Rd (on-ramp)" priority="12" shape="3242.68,8405.27 3220.88,8407.41 3199.51,8410.17 3178.62,8413.59 3158.24,8417.74 3138.48,8422.68 3119.36,8428.60 3101.08,8435.68 3084.07,8444.54 3075.57,8432.62">
        <lane id="x59_on_0" index="0" speed="20.12" length="156.45" width="3.66" shape="3242.86,8407.09 3221.09,8409.23 3199.78,8411.98 3178.95,8415.39 3158.64,8419.53 3138.97,8424.44 3119.96,8430.33 3101.84,8437.35 3091.51,8442.73"/>
        <param key="i24sim.exit" value="59"/>
        <param key="i24sim.kind" value="on"/>
        <param key="i24sim.mm" value="59.290"/>
        <param key="i24sim.road" value="SR 254 Bell Rd"/>
        <param key="i24sim.role" value="ramp"/>
    </edge>
    <edge id="x60_off" from="n10" to="x60_off_end" name="Exit 60 Hickory Hollow Pkwy (off-ramp)" priority="12" shape="4275.60,7559.45 4285.86,7569.89 4264.55,7593.72 4244.51,7617.80 4225.41,7642.96 4205.38,7670.10 4185.72,7695.88 4166.86,7722.18 4148.18,7749.36 4128.14,7777.38">
        <lane id="x60_off_0" index="0" speed="20.12" length="253.05" width="3.66" shape="4282.17,7576.76 4265.94,7594.92 4245.94,7618.94 4226.88,7644.06 4206.84,7671.20 4187.19,7696.97 4168.36,7723.23 4149.68,7750.41 4129.63,7778.44"/>
        <param key="i24sim.exit" value="60"/>
        <param key="i24sim.kind" value="off"/>
        <param key="i24sim.mm" value="60.208"/>
        <param key="i24sim.road" value="Hickory Hollow Pkwy"/>
        <param key="i24sim.role" value="ramp"/>
    </edge>
    <edge id="x60_on" from="x60_on_start" to="n11" name="Exit 60 Hickory Hollow Pkwy (on-ramp)" priority="12" shape="4128.14,7777.38 4093.46,7788.96 4059.15,7801.21 4025.12,7814.02 3991.77,7827.43 3958.95,7841.68 3926.80,7856.78 3895.49,7873.04 3865.48,7891.09 3856.98,7879.17">
        <lane id="x60_on_0" index="0" speed="20.12" length="278.97" width="3.66" shape="4128.72,7779.12 4094.06,7790.69 4059.78,7802.93 4025.78,7815.73 3992.48,7829.12 3959.70,7843.35 3927.61,7858.42 3896.38,7874.64 3872.87,7888.78"/>
        <param key="i24sim.exit" value="60"/>
        <param key="i24sim.kind" value="on"/>
        <param key="i24sim.mm" value="59.890"/>
        <param key="i24sim.road" value="Hickory Hollow Pkwy"/>
        <param key="i24sim.role" value="ramp"/>
    </edge>
    <edge id="x62_off" from="n06" to="x62_off_end" name="Exit 62 SR 171 Old Hickory Blvd (off-ramp)" priority="12" shape="6909.58,4681.81 6920.39,4691.68 6894.32,4724.18 6869.88,4758.18 6846.48,4793.15 6823.92,4828.88 6802.10,4865.28 6780.94,4902.28 6760.38,4939.83 6740.37,4977.89">
        <lane id="x62_off_0" index="0" speed="20.12" length="330.81" width="3.66" shape="6917.07,4698.74 6895.78,4725.29 6871.38,4759.22 6848.01,4794.15 6825.48,4829.84 6803.68,4866.20 6782.54,4903.17 6761.99,4940.70 6741.99,4978.74"/>
        <param key="i24sim.exit" value="62"/>
        <param key="i24sim.kind" value="off"/>
        <param key="i24sim.mm" value="62.742"/>
        <param key="i24sim.road" value="SR 171 Old Hickory Blvd"/>
        <param key="i24sim.role" value="ramp"/>
    </edge>
    <edge id="x62_on" from="x62_on_start" to="n07" name="Exit 62 SR 171 Old Hickory Blvd (on-ramp)" priority="12" shape="6740.37,4977.89 6696.65,5009.62 6653.52,5041.83 6610.98,5074.65 6569.07,5108.07 6527.90,5142.13 6487.58,5176.97 6448.32,5212.77 6410.69,5250.06 6399.88,5240.19">
        <lane id="x62_on_0" index="0" speed="20.12" length="420.12" width="3.66" shape="6741.44,4979.37 6697.73,5011.09 6654.63,5043.29 6612.11,5076.09 6570.22,5109.49 6529.08,5143.53 6488.79,5178.34 6449.58,5214.10 6417.38,5246.00"/>
        <param key="i24sim.exit" value="62"/>
        <param key="i24sim.kind" value="on"/>
        <param key="i24sim.mm" value="62.285"/>
        <param key="i24sim.road" value="SR 171 Old Hickory Blvd"/>
        <param key="i24sim.role" value="ramp"/>
    </edge>
    <edge id="x64_off" from="n02" to="x64_off_end" name="Exit 64 Waldron Rd (off-ramp)" priority="12" shape="9231.31,2510.75 9240.23,2522.35 9202.43,2555.06 9165.94,2589.60 9130.30,2625.25 9095.39,2661.80 9060.97,2699.13 9027.13,2737.10 8993.84,2775.71 8960.98,2814.95">
        <lane id="x64_off_0" index="0" speed="20.12" length="397.01" width="3.66" shape="9235.62,2528.76 9203.66,2556.42 9167.22,2590.91 9131.61,2626.53 9096.72,2663.05 9062.33,2700.36 9028.51,2738.31 8995.23,2776.90 8962.38,2816.12"/>
        <param key="i24sim.exit" value="64"/>
        <param key="i24sim.kind" value="off"/>
        <param key="i24sim.mm" value="64.685"/>
        <param key="i24sim.road" value="Waldron Rd"/>
        <param key="i24sim.role" value="ramp"/>
    </edge>
    <edge id="x64_on" from="x64_on_start" to="n03" name="Exit 64 Waldron Rd (on-ramp)" priority="12" shape="8784.40,2951.89 8738.24,2973.97 8692.44,2996.69 8647.20,3019.92 8602.47,3043.86 8558.36,3068.54 8514.95,3094.14 8472.42,3120.87 8431.23,3149.34 8422.28,3137.76">
        <lane id="x64_on_0" index="0" speed="20.12" length="397.19" width="3.66" shape="8785.19,2953.54 8739.04,2975.62 8693.26,2998.32 8648.05,3021.54 8603.35,3045.47 8559.27,3070.13 8515.90,3095.70 8473.43,3122.40 8438.56,3146.50"/>
        <param key="i24sim.exit" value="64"/>
        <param key="i24sim.kind" value="on"/>
        <param key="i24sim.mm" value="64.041"/>
        <param key="i24sim.road" value="Waldron Rd"/>
        <param key="i24sim.role" value="ramp"/>
    </edge>

    <junction id="dn01" type="priority" x="456.52" y="11003.01" incLanes="ds0_0 ds0_1 ds0_2 ds0_3" intLanes=":dn01_0_0 :dn01_0_1 :dn01_0_2 :dn01_0_3 :dn01_0_4" shape="470.33,11009.31 459.08,10999.94 453.96,11006.08 468.02,11017.80 469.25,11014.84 469.11,11012.26 469.38,11010.87">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="dn02" type="priority" x="206.29" y="11303.45" incLanes="x57_on_0 ds1_0 ds1_1 ds1_2 ds1_3 ds1_4" intLanes=":dn02_0_0 :dn02_1_0 :dn02_1_1 :dn02_1_2 :dn02_1_3 :dn02_1_4" shape="225.86,11314.65 227.92,11307.13 225.68,11309.49 224.01,11311.23 222.90,11312.36 222.35,11312.88 222.36,11312.78 222.94,11312.06 208.87,11300.35 203.68,11306.58 220.56,11320.63">
        <request index="0" response="000000" foes="000000" cont="0"/>
        <request index="1" response="000000" foes="000000" cont="0"/>
        <request index="2" response="000000" foes="000000" cont="0"/>
        <request index="3" response="000000" foes="000000" cont="0"/>
        <request index="4" response="000000" foes="000000" cont="0"/>
        <request index="5" response="000000" foes="000000" cont="0"/>
    </junction>
    <junction id="dn03" type="priority" x="101.21" y="11429.62" incLanes="ds2_0 ds2_1 ds2_2 ds2_3 ds2_4 ds2_5" intLanes=":dn03_0_0 :dn03_0_1 :dn03_0_2 :dn03_0_3 :dn03_0_4" shape="120.64,11440.60 103.77,11426.55 98.65,11432.69 112.71,11444.41 115.39,11442.67 117.96,11442.34 119.27,11441.82">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="dn04" type="priority" x="-751.36" y="12453.28" incLanes="ds3_0 ds3_1 ds3_2 ds3_3 ds3_4" intLanes=":dn04_0_0 :dn04_1_0 :dn04_1_1 :dn04_1_2 :dn04_1_3" shape="-746.27,12471.57 -739.46,12468.15 -737.76,12465.72 -737.15,12464.88 -736.51,12464.07 -735.71,12463.09 -734.63,12461.78 -748.69,12450.07 -753.92,12456.35 -742.67,12465.72 -741.93,12465.00 -742.29,12465.64 -743.13,12466.95 -744.46,12468.93">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="dn05" type="priority" x="-1074.42" y="12841.17" incLanes="x56_on_0 ds4_0 ds4_1 ds4_2 ds4_3" intLanes=":dn05_0_0 :dn05_1_0 :dn05_1_1 :dn05_1_2 :dn05_1_3" shape="-1057.70,12850.07 -1055.64,12842.54 -1057.87,12844.90 -1059.55,12846.65 -1060.65,12847.78 -1061.20,12848.29 -1061.19,12848.19 -1060.61,12847.47 -1071.86,12838.10 -1077.06,12844.34 -1063.00,12856.05">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="dn06" type="priority" x="-1336.94" y="13156.37" incLanes="ds5_0 ds5_1 ds5_2 ds5_3 ds5_4" intLanes=":dn06_0_0 :dn06_0_1 :dn06_0_2 :dn06_0_3" shape="-1320.32,13165.01 -1334.38,13153.30 -1339.50,13159.44 -1328.25,13168.81 -1325.57,13167.08 -1323.00,13166.75 -1321.69,13166.23">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="dn07" type="dead_end" x="-2820.01" y="14937.05" incLanes="ds6_0 ds6_1 ds6_2 ds6_3" intLanes="" shape="-2808.76,14946.42 -2820.01,14937.05"/>
    <junction id="n00" type="dead_end" x="10831.05" y="1000.33" incLanes="" intLanes="" shape="10831.05,1000.33 10842.52,1009.42"/>
    <junction id="n01" type="priority" x="9462.33" y="2333.00" incLanes="ml01_0 ml01_1 ml01_2 ml01_3" intLanes=":n01_0_0 :n01_0_1 :n01_0_2 :n01_0_3 :n01_0_4" shape="9474.46,2342.12 9465.49,2330.55 9459.17,2335.45 9470.37,2349.92 9472.21,2347.30 9472.63,2344.75 9473.19,2343.45">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="n02" type="priority" x="9231.31" y="2510.75" incLanes="ml02_0 ml02_1 ml02_2 ml02_3 ml02_4" intLanes=":n02_0_0 :n02_1_0 :n02_1_1 :n02_1_2 :n02_1_3" shape="9231.81,2529.64 9239.43,2527.88 9245.63,2522.83 9234.47,2508.32 9228.05,2513.26 9236.97,2524.87 9237.80,2524.31 9237.26,2524.84 9236.09,2525.90 9234.27,2527.50">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="n03" type="priority" x="8422.28" y="3137.76" incLanes="x64_on_0 ml03_0 ml03_1 ml03_2 ml03_3" intLanes=":n03_0_0 :n03_1_0 :n03_1_1 :n03_1_2 :n03_1_3" shape="8436.75,3149.97 8440.38,3143.02 8437.69,3144.87 8435.69,3146.23 8434.36,3147.11 8433.71,3147.51 8433.75,3147.42 8434.46,3146.85 8425.51,3135.26 8419.11,3140.21 8430.30,3154.69">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="n04" type="priority" x="8185.93" y="3325.61" incLanes="ml04_0 ml04_1 ml04_2 ml04_3 ml04_4" intLanes=":n04_0_0 :n04_0_1 :n04_0_2 :n04_0_3" shape="8200.94,3336.82 8188.95,3322.99 8182.91,3328.23 8192.50,3339.29 8195.42,3338.01 8198.01,3338.10 8199.39,3337.80">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="n05" type="priority" x="7005.22" y="4577.09" incLanes="ml05_0 ml05_1 ml05_2 ml05_3" intLanes=":n05_0_0 :n05_0_1 :n05_0_2 :n05_0_3 :n05_0_4" shape="7018.73,4584.01 7007.92,4574.14 7002.52,4580.04 7016.04,4592.38 7017.39,4589.49 7017.37,4586.90 7017.70,4585.53">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="n06" type="priority" x="6909.58" y="4681.81" incLanes="ml06_0 ml06_1 ml06_2 ml06_3 ml06_4" intLanes=":n06_0_0 :n06_1_0 :n06_1_1 :n06_1_2 :n06_1_3" shape="6913.50,4700.27 6920.65,4697.21 6925.85,4691.13 6912.34,4678.79 6906.86,4684.79 6917.67,4694.66 6918.41,4693.97 6917.98,4694.58 6917.02,4695.84 6915.52,4697.74">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="n07" type="priority" x="6399.88" y="5240.19" incLanes="x62_on_0 ml07_0 ml07_1 ml07_2 ml07_3" intLanes=":n07_0_0 :n07_1_0 :n07_1_1 :n07_1_2 :n07_1_3" shape="6416.20,5249.75 6418.57,5242.25 6416.24,5244.55 6414.51,5246.25 6413.35,5247.35 6412.79,5247.86 6412.81,5247.77 6413.41,5247.08 6402.60,5237.21 6397.15,5243.18 6410.66,5255.52">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="n08" type="priority" x="5639.18" y="6073.24" incLanes="ml08_0 ml08_1 ml08_2 ml08_3 ml08_4" intLanes=":n08_0_0 :n08_0_1 :n08_0_2 :n08_0_3" shape="5655.39,6082.63 5641.88,6070.29 5636.48,6076.19 5647.29,6086.07 5650.05,6084.46 5652.63,6084.25 5653.96,6083.79">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="n09" type="priority" x="4633.91" y="7174.91" incLanes="ml09_0 ml09_1 ml09_2 ml09_3" intLanes=":n09_0_0 :n09_0_1 :n09_0_2 :n09_0_3 :n09_0_4" shape="4647.43,7181.81 4636.60,7171.95 4631.22,7177.87 4644.74,7190.19 4646.10,7187.30 4646.07,7184.71 4646.40,7183.34">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="n10" type="priority" x="4275.60" y="7559.45" incLanes="ml10_0 ml10_1 ml10_2 ml10_3 ml10_4" intLanes=":n10_0_0 :n10_1_0 :n10_1_1 :n10_1_2 :n10_1_3" shape="4278.52,7578.10 4285.82,7575.43 4291.34,7569.64 4278.51,7556.59 4272.72,7562.28 4282.98,7572.72 4283.75,7572.07 4283.29,7572.66 4282.27,7573.87 4280.67,7575.68">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="n11" type="priority" x="3856.98" y="7879.17" incLanes="x60_on_0 ml11_0 ml11_1 ml11_2 ml11_3" intLanes=":n11_0_0 :n11_1_0 :n11_1_1 :n11_1_2 :n11_1_3" shape="3870.91,7892.09 3874.83,7885.47 3872.06,7887.12 3870.00,7888.33 3868.63,7889.10 3867.96,7889.43 3868.00,7889.32 3868.74,7888.77 3860.24,7876.85 3853.61,7881.57 3864.23,7896.48">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="n12" type="priority" x="3382.82" y="8216.49" incLanes="ml12_0 ml12_1 ml12_2 ml12_3 ml12_4" intLanes=":n12_0_0 :n12_1_0 :n12_1_1 :n12_1_2 :n12_1_3" shape="3382.95,8235.53 3390.40,8233.99 3392.66,8232.08 3393.47,8231.43 3394.30,8230.81 3395.32,8230.07 3396.71,8229.09 3386.18,8214.12 3379.50,8218.82 3387.93,8230.80 3388.83,8230.30 3388.32,8230.83 3387.17,8231.88 3385.38,8233.44">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="n13" type="priority" x="3075.57" y="8432.62" incLanes="x59_on_0 ml13_0 ml13_1 ml13_2 ml13_3" intLanes=":n13_0_0 :n13_1_0 :n13_1_1 :n13_1_2 :n13_1_3" shape="3089.53,8445.82 3093.49,8439.63 3090.70,8441.07 3088.62,8442.10 3087.24,8442.73 3086.56,8442.96 3086.59,8442.79 3087.33,8442.22 3078.83,8430.30 3072.10,8435.09 3082.73,8449.99 3085.15,8448.29 3086.02,8447.73 3086.92,8447.21 3088.03,8446.61">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="n14" type="priority" x="2783.39" y="8640.11" incLanes="ml14_0 ml14_1 ml14_2 ml14_3 ml14_4" intLanes=":n14_0_0 :n14_0_1 :n14_0_2 :n14_0_3" shape="2797.25,8652.71 2786.65,8637.79 2780.13,8642.43 2788.61,8654.36 2791.65,8653.37 2794.21,8653.70 2795.62,8653.54">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="n15" type="priority" x="873.17" y="10507.14" incLanes="ml15_0 ml15_1 ml15_2 ml15_3" intLanes=":n15_0_0 :n15_0_1 :n15_0_2 :n15_0_3 :n15_0_4" shape="886.93,10513.54 875.76,10504.09 870.59,10510.20 884.56,10522.01 885.81,10519.07 885.68,10516.48 885.97,10515.10">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="n16" type="priority" x="721.34" y="10686.52" incLanes="ml16_0 ml16_1 ml16_2 ml16_3 ml16_4" intLanes=":n16_0_0 :n16_1_0 :n16_1_1 :n16_1_2 :n16_1_3" shape="725.88,10704.71 732.99,10701.40 738.00,10695.17 724.03,10683.34 718.75,10689.58 729.92,10699.04 730.64,10698.29 730.23,10698.90 729.30,10700.18 727.85,10702.12">
        <request index="0" response="00000" foes="00000" cont="0"/>
        <request index="1" response="00000" foes="00000" cont="0"/>
        <request index="2" response="00000" foes="00000" cont="0"/>
        <request index="3" response="00000" foes="00000" cont="0"/>
        <request index="4" response="00000" foes="00000" cont="0"/>
    </junction>
    <junction id="n17" type="priority" x="520.52" y="10926.17" incLanes="ml17_0 ml17_1 ml17_2 ml17_3" intLanes=":n17_0_0 :n17_0_1 :n17_0_2 :n17_0_3" shape="531.87,10935.42 520.62,10926.06 520.42,10926.28 531.67,10935.65">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="x56_off_end" type="dead_end" x="-844.46" y="12681.70" incLanes="x56_off_0" intLanes="" shape="-841.01,12682.92 -844.46,12681.70"/>
    <junction id="x56_on_start" type="dead_end" x="-793.72" y="12620.77" incLanes="" intLanes="" shape="-793.72,12620.77 -791.56,12623.72"/>
    <junction id="x57_off_end" type="dead_end" x="521.98" y="11041.09" incLanes="x57_off_0" intLanes="" shape="525.23,11042.78 521.98,11041.09"/>
    <junction id="x57_on_start" type="dead_end" x="489.49" y="11085.77" incLanes="" intLanes="" shape="489.49,11085.77 491.65,11088.72"/>
    <junction id="x59_off_end" type="dead_end" x="3242.68" y="8405.27" incLanes="x59_off_0" intLanes="" shape="3245.75,8407.27 3242.68,8405.27"/>
    <junction id="x59_on_start" type="dead_end" x="3242.68" y="8405.27" incLanes="" intLanes="" shape="3242.68,8405.27 3243.04,8408.91"/>
    <junction id="x60_off_end" type="dead_end" x="4128.14" y="7777.38" incLanes="x60_off_0" intLanes="" shape="4131.12,7779.51 4128.14,7777.38"/>
    <junction id="x60_on_start" type="dead_end" x="4128.14" y="7777.38" incLanes="" intLanes="" shape="4128.14,7777.38 4129.30,7780.85"/>
    <junction id="x62_off_end" type="dead_end" x="6740.37" y="4977.89" incLanes="x62_off_0" intLanes="" shape="6743.61,4979.59 6740.37,4977.89"/>
    <junction id="x62_on_start" type="dead_end" x="6740.37" y="4977.89" incLanes="" intLanes="" shape="6740.37,4977.89 6742.52,4980.85"/>
    <junction id="x64_off_end" type="dead_end" x="8960.98" y="2814.95" incLanes="x64_off_0" intLanes="" shape="8963.79,2817.30 8960.98,2814.95"/>
    <junction id="x64_on_start" type="dead_end" x="8784.40" y="2951.89" incLanes="" intLanes="" shape="8784.40,2951.89 8785.98,2955.19"/>

    <connection from="ds0" to="ds1" fromLane="0" toLane="0" via=":dn01_0_0" dir="s" state="M"/>
    <connection from="ds0" to="ds1" fromLane="0" toLane="1" via=":dn01_0_1" dir="s" state="M"/>
    <connection from="ds0" to="ds1" fromLane="1" toLane="2" via=":dn01_0_2" dir="s" state="M"/>
    <connection from="ds0" to="ds1" fromLane="2" toLane="3" via=":dn01_0_3" dir="s" state="M"/>
    <connection from="ds0" to="ds1" fromLane="3" toLane="4" via=":dn01_0_4" dir="s" state="M"/>
    <connection from="ds1" to="ds2" fromLane="0" toLane="1" via=":dn02_1_0" dir="s" state="M"/>
    <connection from="ds1" to="ds2" fromLane="1" toLane="2" via=":dn02_1_1" dir="s" state="M"/>
    <connection from="ds1" to="ds2" fromLane="2" toLane="3" via=":dn02_1_2" dir="s" state="M"/>
    <connection from="ds1" to="ds2" fromLane="3" toLane="4" via=":dn02_1_3" dir="s" state="M"/>
    <connection from="ds1" to="ds2" fromLane="4" toLane="5" via=":dn02_1_4" dir="s" state="M"/>
    <connection from="ds2" to="ds3" fromLane="1" toLane="0" via=":dn03_0_0" dir="s" state="M"/>
    <connection from="ds2" to="ds3" fromLane="2" toLane="1" via=":dn03_0_1" dir="s" state="M"/>
    <connection from="ds2" to="ds3" fromLane="3" toLane="2" via=":dn03_0_2" dir="s" state="M"/>
    <connection from="ds2" to="ds3" fromLane="4" toLane="3" via=":dn03_0_3" dir="s" state="M"/>
    <connection from="ds2" to="ds3" fromLane="5" toLane="4" via=":dn03_0_4" dir="s" state="M"/>
    <connection from="ds3" to="x56_off" fromLane="0" toLane="0" via=":dn04_0_0" dir="r" state="M"/>
    <connection from="ds3" to="ds4" fromLane="1" toLane="0" via=":dn04_1_0" dir="s" state="M"/>
    <connection from="ds3" to="ds4" fromLane="2" toLane="1" via=":dn04_1_1" dir="s" state="M"/>
    <connection from="ds3" to="ds4" fromLane="3" toLane="2" via=":dn04_1_2" dir="s" state="M"/>
    <connection from="ds3" to="ds4" fromLane="4" toLane="3" via=":dn04_1_3" dir="s" state="M"/>
    <connection from="ds4" to="ds5" fromLane="0" toLane="1" via=":dn05_1_0" dir="s" state="M"/>
    <connection from="ds4" to="ds5" fromLane="1" toLane="2" via=":dn05_1_1" dir="s" state="M"/>
    <connection from="ds4" to="ds5" fromLane="2" toLane="3" via=":dn05_1_2" dir="s" state="M"/>
    <connection from="ds4" to="ds5" fromLane="3" toLane="4" via=":dn05_1_3" dir="s" state="M"/>
    <connection from="ds5" to="ds6" fromLane="1" toLane="0" via=":dn06_0_0" dir="s" state="M"/>
    <connection from="ds5" to="ds6" fromLane="2" toLane="1" via=":dn06_0_1" dir="s" state="M"/>
    <connection from="ds5" to="ds6" fromLane="3" toLane="2" via=":dn06_0_2" dir="s" state="M"/>
    <connection from="ds5" to="ds6" fromLane="4" toLane="3" via=":dn06_0_3" dir="s" state="M"/>
    <connection from="ml01" to="ml02" fromLane="0" toLane="0" via=":n01_0_0" dir="s" state="M"/>
    <connection from="ml01" to="ml02" fromLane="0" toLane="1" via=":n01_0_1" dir="s" state="M"/>
    <connection from="ml01" to="ml02" fromLane="1" toLane="2" via=":n01_0_2" dir="s" state="M"/>
    <connection from="ml01" to="ml02" fromLane="2" toLane="3" via=":n01_0_3" dir="s" state="M"/>
    <connection from="ml01" to="ml02" fromLane="3" toLane="4" via=":n01_0_4" dir="s" state="M"/>
    <connection from="ml02" to="x64_off" fromLane="0" toLane="0" via=":n02_0_0" dir="r" state="M"/>
    <connection from="ml02" to="ml03" fromLane="1" toLane="0" via=":n02_1_0" dir="s" state="M"/>
    <connection from="ml02" to="ml03" fromLane="2" toLane="1" via=":n02_1_1" dir="s" state="M"/>
    <connection from="ml02" to="ml03" fromLane="3" toLane="2" via=":n02_1_2" dir="s" state="M"/>
    <connection from="ml02" to="ml03" fromLane="4" toLane="3" via=":n02_1_3" dir="s" state="M"/>
    <connection from="ml03" to="ml04" fromLane="0" toLane="1" via=":n03_1_0" dir="s" state="M"/>
    <connection from="ml03" to="ml04" fromLane="1" toLane="2" via=":n03_1_1" dir="s" state="M"/>
    <connection from="ml03" to="ml04" fromLane="2" toLane="3" via=":n03_1_2" dir="s" state="M"/>
    <connection from="ml03" to="ml04" fromLane="3" toLane="4" via=":n03_1_3" dir="s" state="M"/>
    <connection from="ml04" to="ml05" fromLane="1" toLane="0" via=":n04_0_0" dir="s" state="M"/>
    <connection from="ml04" to="ml05" fromLane="2" toLane="1" via=":n04_0_1" dir="s" state="M"/>
    <connection from="ml04" to="ml05" fromLane="3" toLane="2" via=":n04_0_2" dir="s" state="M"/>
    <connection from="ml04" to="ml05" fromLane="4" toLane="3" via=":n04_0_3" dir="s" state="M"/>
    <connection from="ml05" to="ml06" fromLane="0" toLane="0" via=":n05_0_0" dir="s" state="M"/>
    <connection from="ml05" to="ml06" fromLane="0" toLane="1" via=":n05_0_1" dir="s" state="M"/>
    <connection from="ml05" to="ml06" fromLane="1" toLane="2" via=":n05_0_2" dir="s" state="M"/>
    <connection from="ml05" to="ml06" fromLane="2" toLane="3" via=":n05_0_3" dir="s" state="M"/>
    <connection from="ml05" to="ml06" fromLane="3" toLane="4" via=":n05_0_4" dir="s" state="M"/>
    <connection from="ml06" to="x62_off" fromLane="0" toLane="0" via=":n06_0_0" dir="r" state="M"/>
    <connection from="ml06" to="ml07" fromLane="1" toLane="0" via=":n06_1_0" dir="s" state="M"/>
    <connection from="ml06" to="ml07" fromLane="2" toLane="1" via=":n06_1_1" dir="s" state="M"/>
    <connection from="ml06" to="ml07" fromLane="3" toLane="2" via=":n06_1_2" dir="s" state="M"/>
    <connection from="ml06" to="ml07" fromLane="4" toLane="3" via=":n06_1_3" dir="s" state="M"/>
    <connection from="ml07" to="ml08" fromLane="0" toLane="1" via=":n07_1_0" dir="s" state="M"/>
    <connection from="ml07" to="ml08" fromLane="1" toLane="2" via=":n07_1_1" dir="s" state="M"/>
    <connection from="ml07" to="ml08" fromLane="2" toLane="3" via=":n07_1_2" dir="s" state="M"/>
    <connection from="ml07" to="ml08" fromLane="3" toLane="4" via=":n07_1_3" dir="s" state="M"/>
    <connection from="ml08" to="ml09" fromLane="1" toLane="0" via=":n08_0_0" dir="s" state="M"/>
    <connection from="ml08" to="ml09" fromLane="2" toLane="1" via=":n08_0_1" dir="s" state="M"/>
    <connection from="ml08" to="ml09" fromLane="3" toLane="2" via=":n08_0_2" dir="s" state="M"/>
    <connection from="ml08" to="ml09" fromLane="4" toLane="3" via=":n08_0_3" dir="s" state="M"/>
    <connection from="ml09" to="ml10" fromLane="0" toLane="0" via=":n09_0_0" dir="s" state="M"/>
    <connection from="ml09" to="ml10" fromLane="0" toLane="1" via=":n09_0_1" dir="s" state="M"/>
    <connection from="ml09" to="ml10" fromLane="1" toLane="2" via=":n09_0_2" dir="s" state="M"/>
    <connection from="ml09" to="ml10" fromLane="2" toLane="3" via=":n09_0_3" dir="s" state="M"/>
    <connection from="ml09" to="ml10" fromLane="3" toLane="4" via=":n09_0_4" dir="s" state="M"/>
    <connection from="ml10" to="x60_off" fromLane="0" toLane="0" via=":n10_0_0" dir="r" state="M"/>
    <connection from="ml10" to="ml11" fromLane="1" toLane="0" via=":n10_1_0" dir="s" state="M"/>
    <connection from="ml10" to="ml11" fromLane="2" toLane="1" via=":n10_1_1" dir="s" state="M"/>
    <connection from="ml10" to="ml11" fromLane="3" toLane="2" via=":n10_1_2" dir="s" state="M"/>
    <connection from="ml10" to="ml11" fromLane="4" toLane="3" via=":n10_1_3" dir="s" state="M"/>
    <connection from="ml11" to="ml12" fromLane="0" toLane="1" via=":n11_1_0" dir="s" state="M"/>
    <connection from="ml11" to="ml12" fromLane="1" toLane="2" via=":n11_1_1" dir="s" state="M"/>
    <connection from="ml11" to="ml12" fromLane="2" toLane="3" via=":n11_1_2" dir="s" state="M"/>
    <connection from="ml11" to="ml12" fromLane="3" toLane="4" via=":n11_1_3" dir="s" state="M"/>
    <connection from="ml12" to="x59_off" fromLane="0" toLane="0" via=":n12_0_0" dir="r" state="M"/>
    <connection from="ml12" to="ml13" fromLane="1" toLane="0" via=":n12_1_0" dir="s" state="M"/>
    <connection from="ml12" to="ml13" fromLane="2" toLane="1" via=":n12_1_1" dir="s" state="M"/>
    <connection from="ml12" to="ml13" fromLane="3" toLane="2" via=":n12_1_2" dir="s" state="M"/>
    <connection from="ml12" to="ml13" fromLane="4" toLane="3" via=":n12_1_3" dir="s" state="M"/>
    <connection from="ml13" to="ml14" fromLane="0" toLane="1" via=":n13_1_0" dir="s" state="M"/>
    <connection from="ml13" to="ml14" fromLane="1" toLane="2" via=":n13_1_1" dir="s" state="M"/>
    <connection from="ml13" to="ml14" fromLane="2" toLane="3" via=":n13_1_2" dir="s" state="M"/>
    <connection from="ml13" to="ml14" fromLane="3" toLane="4" via=":n13_1_3" dir="s" state="M"/>
    <connection from="ml14" to="ml15" fromLane="1" toLane="0" via=":n14_0_0" dir="s" state="M"/>
    <connection from="ml14" to="ml15" fromLane="2" toLane="1" via=":n14_0_1" dir="s" state="M"/>
    <connection from="ml14" to="ml15" fromLane="3" toLane="2" via=":n14_0_2" dir="s" state="M"/>
    <connection from="ml14" to="ml15" fromLane="4" toLane="3" via=":n14_0_3" dir="s" state="M"/>
    <connection from="ml15" to="ml16" fromLane="0" toLane="0" via=":n15_0_0" dir="s" state="M"/>
    <connection from="ml15" to="ml16" fromLane="0" toLane="1" via=":n15_0_1" dir="s" state="M"/>
    <connection from="ml15" to="ml16" fromLane="1" toLane="2" via=":n15_0_2" dir="s" state="M"/>
    <connection from="ml15" to="ml16" fromLane="2" toLane="3" via=":n15_0_3" dir="s" state="M"/>
    <connection from="ml15" to="ml16" fromLane="3" toLane="4" via=":n15_0_4" dir="s" state="M"/>
    <connection from="ml16" to="x57_off" fromLane="0" toLane="0" via=":n16_0_0" dir="r" state="M"/>
    <connection from="ml16" to="ml17" fromLane="1" toLane="0" via=":n16_1_0" dir="s" state="M"/>
    <connection from="ml16" to="ml17" fromLane="2" toLane="1" via=":n16_1_1" dir="s" state="M"/>
    <connection from="ml16" to="ml17" fromLane="3" toLane="2" via=":n16_1_2" dir="s" state="M"/>
    <connection from="ml16" to="ml17" fromLane="4" toLane="3" via=":n16_1_3" dir="s" state="M"/>
    <connection from="ml17" to="ds0" fromLane="0" toLane="0" via=":n17_0_0" dir="s" state="M"/>
    <connection from="ml17" to="ds0" fromLane="1" toLane="1" via=":n17_0_1" dir="s" state="M"/>
    <connection from="ml17" to="ds0" fromLane="2" toLane="2" via=":n17_0_2" dir="s" state="M"/>
    <connection from="ml17" to="ds0" fromLane="3" toLane="3" via=":n17_0_3" dir="s" state="M"/>
    <connection from="x56_on" to="ds5" fromLane="0" toLane="0" via=":dn05_0_0" dir="r" state="M"/>
    <connection from="x57_on" to="ds2" fromLane="0" toLane="0" via=":dn02_0_0" dir="r" state="M"/>
    <connection from="x59_on" to="ml14" fromLane="0" toLane="0" via=":n13_0_0" dir="r" state="M"/>
    <connection from="x60_on" to="ml12" fromLane="0" toLane="0" via=":n11_0_0" dir="r" state="M"/>
    <connection from="x62_on" to="ml08" fromLane="0" toLane="0" via=":n07_0_0" dir="r" state="M"/>
    <connection from="x64_on" to="ml04" fromLane="0" toLane="0" via=":n03_0_0" dir="r" state="M"/>

    <connection from=":dn01_0" to="ds1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":dn01_0" to="ds1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":dn01_0" to="ds1" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":dn01_0" to="ds1" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":dn01_0" to="ds1" fromLane="4" toLane="4" dir="s" state="M"/>
    <connection from=":dn02_0" to="ds2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":dn02_1" to="ds2" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":dn02_1" to="ds2" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":dn02_1" to="ds2" fromLane="2" toLane="3" dir="s" state="M"/>
    <connection from=":dn02_1" to="ds2" fromLane="3" toLane="4" dir="s" state="M"/>
    <connection from=":dn02_1" to="ds2" fromLane="4" toLane="5" dir="s" state="M"/>
    <connection from=":dn03_0" to="ds3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":dn03_0" to="ds3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":dn03_0" to="ds3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":dn03_0" to="ds3" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":dn03_0" to="ds3" fromLane="4" toLane="4" dir="s" state="M"/>
    <connection from=":dn04_0" to="x56_off" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":dn04_1" to="ds4" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":dn04_1" to="ds4" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":dn04_1" to="ds4" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":dn04_1" to="ds4" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":dn05_0" to="ds5" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":dn05_1" to="ds5" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":dn05_1" to="ds5" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":dn05_1" to="ds5" fromLane="2" toLane="3" dir="s" state="M"/>
    <connection from=":dn05_1" to="ds5" fromLane="3" toLane="4" dir="s" state="M"/>
    <connection from=":dn06_0" to="ds6" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":dn06_0" to="ds6" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":dn06_0" to="ds6" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":dn06_0" to="ds6" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":n01_0" to="ml02" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n01_0" to="ml02" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":n01_0" to="ml02" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":n01_0" to="ml02" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":n01_0" to="ml02" fromLane="4" toLane="4" dir="s" state="M"/>
    <connection from=":n02_0" to="x64_off" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n02_1" to="ml03" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n02_1" to="ml03" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":n02_1" to="ml03" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":n02_1" to="ml03" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":n03_0" to="ml04" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n03_1" to="ml04" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":n03_1" to="ml04" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":n03_1" to="ml04" fromLane="2" toLane="3" dir="s" state="M"/>
    <connection from=":n03_1" to="ml04" fromLane="3" toLane="4" dir="s" state="M"/>
    <connection from=":n04_0" to="ml05" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n04_0" to="ml05" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":n04_0" to="ml05" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":n04_0" to="ml05" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":n05_0" to="ml06" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n05_0" to="ml06" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":n05_0" to="ml06" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":n05_0" to="ml06" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":n05_0" to="ml06" fromLane="4" toLane="4" dir="s" state="M"/>
    <connection from=":n06_0" to="x62_off" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n06_1" to="ml07" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n06_1" to="ml07" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":n06_1" to="ml07" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":n06_1" to="ml07" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":n07_0" to="ml08" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n07_1" to="ml08" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":n07_1" to="ml08" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":n07_1" to="ml08" fromLane="2" toLane="3" dir="s" state="M"/>
    <connection from=":n07_1" to="ml08" fromLane="3" toLane="4" dir="s" state="M"/>
    <connection from=":n08_0" to="ml09" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n08_0" to="ml09" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":n08_0" to="ml09" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":n08_0" to="ml09" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":n09_0" to="ml10" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n09_0" to="ml10" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":n09_0" to="ml10" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":n09_0" to="ml10" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":n09_0" to="ml10" fromLane="4" toLane="4" dir="s" state="M"/>
    <connection from=":n10_0" to="x60_off" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n10_1" to="ml11" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n10_1" to="ml11" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":n10_1" to="ml11" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":n10_1" to="ml11" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":n11_0" to="ml12" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n11_1" to="ml12" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":n11_1" to="ml12" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":n11_1" to="ml12" fromLane="2" toLane="3" dir="s" state="M"/>
    <connection from=":n11_1" to="ml12" fromLane="3" toLane="4" dir="s" state="M"/>
    <connection from=":n12_0" to="x59_off" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n12_1" to="ml13" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n12_1" to="ml13" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":n12_1" to="ml13" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":n12_1" to="ml13" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":n13_0" to="ml14" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n13_1" to="ml14" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":n13_1" to="ml14" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":n13_1" to="ml14" fromLane="2" toLane="3" dir="s" state="M"/>
    <connection from=":n13_1" to="ml14" fromLane="3" toLane="4" dir="s" state="M"/>
    <connection from=":n14_0" to="ml15" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n14_0" to="ml15" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":n14_0" to="ml15" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":n14_0" to="ml15" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":n15_0" to="ml16" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n15_0" to="ml16" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":n15_0" to="ml16" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":n15_0" to="ml16" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":n15_0" to="ml16" fromLane="4" toLane="4" dir="s" state="M"/>
    <connection from=":n16_0" to="x57_off" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n16_1" to="ml17" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n16_1" to="ml17" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":n16_1" to="ml17" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":n16_1" to="ml17" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":n17_0" to="ds0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n17_0" to="ds0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":n17_0" to="ds0" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":n17_0" to="ds0" fromLane="3" toLane="3" dir="s" state="M"/>

</net>
