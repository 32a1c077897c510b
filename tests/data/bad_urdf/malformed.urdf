<robot name="broken"><link name="base"/><link name="a">
<joint name="j" type="continuous"><parent link="base"/>
