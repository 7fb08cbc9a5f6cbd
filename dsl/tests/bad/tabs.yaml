scenario: x
duration: 1 s
object:
	mass: 1 kg
